//! The work allowance of one file (`max_file_work`), shared by every computation of a replay.
//!
//! Each computation has a bound of its own (`max_terms` for a product, `max_groebner_steps` for
//! a Gröbner basis or a reduction), but a file can repeat a costly claim many times. So the
//! replay opens a [`FileScope`], and every Gröbner computation, reduction and product expansion
//! charges the units it uses (one per term it forms) to this thread's allowance; when it runs
//! out, each further computation stops with a limit error or an undecided verdict that names
//! `max_file_work`. Outside a scope nothing is metered.

use std::cell::Cell;

thread_local! {
    /// (units left, the allowance the scope started with); `None` outside a scope.
    static LEFT: Cell<Option<(u64, u64)>> = const { Cell::new(None) };
}

/// While alive, the work of this thread is metered against `units`; dropping it restores what
/// was in force before (a replay inside a replay gets its own allowance).
pub struct FileScope {
    previous: Option<(u64, u64)>,
}

impl FileScope {
    pub fn new(units: u64) -> FileScope {
        FileScope { previous: LEFT.with(|l| l.replace(Some((units, units)))) }
    }
}

impl Drop for FileScope {
    fn drop(&mut self) {
        LEFT.with(|l| l.set(self.previous));
    }
}

/// The units left (`u64::MAX` outside a scope).
pub fn left() -> u64 {
    LEFT.with(|l| l.get().map_or(u64::MAX, |(left, _)| left))
}

/// The allowance of the scope in force, if any.
pub fn allowance() -> Option<u64> {
    LEFT.with(|l| l.get().map(|(_, all)| all))
}

/// Charges `units` that were used (all that is left, if fewer).
pub fn spend(units: u64) {
    LEFT.with(|l| {
        if let Some((left, all)) = l.get() {
            l.set(Some((left.saturating_sub(units), all)));
        }
    })
}

/// Charges `units` about to be used: `false`, leaving nothing, when fewer are left.
pub fn charge(units: u64) -> bool {
    let enough = left() >= units;
    spend(if enough { units } else { u64::MAX });
    enough
}

/// True when the allowance in force is used up.
pub fn exhausted() -> bool {
    left() == 0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scopes_meter_and_restore() {
        assert_eq!(left(), u64::MAX);
        assert!(charge(u64::MAX - 1));
        assert_eq!(left(), u64::MAX, "nothing is metered outside a scope");
        {
            let _outer = FileScope::new(10);
            assert!(charge(4));
            assert_eq!(left(), 6);
            {
                let _inner = FileScope::new(3);
                assert!(!charge(5));
                assert!(exhausted());
            }
            assert_eq!((left(), allowance()), (6, Some(10)));
            assert!(!charge(7));
            assert_eq!(left(), 0);
        }
        assert_eq!((left(), allowance()), (u64::MAX, None));
    }
}
