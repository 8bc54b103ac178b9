//! A kite design, loaded from a `.kite.ron` file or a string.

use crate::errors::value_error;
use airtens_physics::design::KiteDesign;
use pyo3::prelude::*;

/// A kite design (`.kite.ron`): its rods, cables, sails, bridle, tether and
/// launch. Load one with `Design.load(path)` or `Design.from_str(text)`; a
/// bad file raises `ValueError` naming the field and the line.
#[pyclass(frozen, module = "airtens")]
#[derive(Clone)]
pub struct Design {
    pub(crate) inner: KiteDesign,
}

#[pymethods]
impl Design {
    /// Loads a design file.
    #[staticmethod]
    fn load(path: std::path::PathBuf) -> PyResult<Design> {
        KiteDesign::load(&path)
            .map(|inner| Design { inner })
            .map_err(value_error)
    }

    /// Parses a design from its text (`name` is how messages call it).
    #[staticmethod]
    #[pyo3(signature = (text, name = "<string>"))]
    fn from_str(text: &str, name: &str) -> PyResult<Design> {
        KiteDesign::from_ron(text, name)
            .map(|inner| Design { inner })
            .map_err(value_error)
    }

    /// The reference kite of the report (`assets/kites/reference.kite.ron`,
    /// built in).
    #[staticmethod]
    fn reference() -> Design {
        let text = include_str!("../../assets/kites/reference.kite.ron");
        Design {
            inner: KiteDesign::from_ron(text, "reference.kite.ron")
                .expect("the built-in reference design parses"),
        }
    }

    /// The same design with `nodes` point masses per rod (at least 3).
    fn with_nodes(&self, nodes: usize) -> PyResult<Design> {
        if nodes < 3 {
            return Err(value_error(format!(
                "a rod needs at least 3 nodes, not {nodes}"
            )));
        }
        Ok(Design {
            inner: self.inner.with_nodes(nodes),
        })
    }

    /// The design's name.
    #[getter]
    fn name(&self) -> String {
        self.inner.name.clone()
    }

    /// Its size (the spine's length), m.
    #[getter]
    fn size(&self) -> f64 {
        self.inner.size
    }

    fn __repr__(&self) -> String {
        format!("Design({:?}, size={} m)", self.inner.name, self.inner.size)
    }
}
