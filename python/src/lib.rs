//! Python bindings of the airtens engine (`airtens._airtens`): a kite
//! design, a world of kites stepped with the GIL released, state and
//! telemetry as numpy arrays, steering and reel inputs. The Python package
//! `airtens` re-exports these and adds the Gymnasium environments.

mod design;
mod errors;
mod wind;
mod world;

use pyo3::prelude::*;

/// The native module.
#[pymodule]
fn _airtens(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<design::Design>()?;
    m.add_class::<world::World>()?;
    m.add_class::<world::AngleHold>()?;
    m.add("FrozenError", m.py().get_type::<errors::FrozenError>())?;
    m.add("SAMPLE_FIELDS", world::SAMPLE_FIELDS.to_vec())?;
    Ok(())
}
