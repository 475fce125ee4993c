//! versor-derive (to be written).
