//! The library half of the `versor` command (package `versor-cli`): the generated documents,
//! shared by the command and the test suite's staleness test. Not a stable API: the command is
//! the interface.

pub mod docgen;
