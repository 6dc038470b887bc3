//! URDF import (`urdf::from_str`, `urdf::from_file`): the vendored public models (`tests/data/`)
//! against the documents and against independent references (a closed form, RNEA columns,
//! the energy identity), the export → import round trip, every bad-document case, and a fuzz
//! of the importer on mutated documents. One test binary (`cargo test --test urdf`).

mod bad_documents;
mod contract;
mod fuzz;
mod models;
mod references;
mod round_trip;
mod support;
