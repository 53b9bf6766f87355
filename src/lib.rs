//! The `densegrasp` package's library: the parts of the command line that tests and other
//! programs reuse.

pub mod serve;
