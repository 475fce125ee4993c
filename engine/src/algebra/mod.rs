//! Exact algebra: rationals, monomials, canonical polynomials, Gröbner bases.
