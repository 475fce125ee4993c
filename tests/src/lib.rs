//! The verification suite lives in `tests/tests/`.
