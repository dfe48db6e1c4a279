//! Output writers: every file is written to a temporary name and renamed.

pub mod atomic;
pub mod csv;
pub mod summary;
pub mod vtu;

pub use atomic::{write_atomic, write_atomic_bytes, write_atomic_string};
pub use csv::{read_csv, CsvTable};
pub use summary::{peak_memory_bytes, Summary};
pub use vtu::{write_vtu, Frame, Pvd};
