//! The extension module `sinar._sinar`; the package `sinar` (python/sinar/) re-exports it.

mod brain;
mod episodes;
mod errors;
mod lab;
mod seam;
mod world;

use pyo3::prelude::*;

#[pymodule]
fn _sinar(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("SinarError", m.py().get_type::<errors::SinarError>())?;
    m.add("SENSORS", sensorimotor::THESIS_SENSOR_COUNT)?;
    m.add("CHANNELS", crate::observation::CHANNELS)?;
    seam::register(m)?;
    world::register(m)?;
    brain::register(m)?;
    episodes::register(m)?;
    lab::register(m)?;
    Ok(())
}
