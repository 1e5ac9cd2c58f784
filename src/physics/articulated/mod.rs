//! The tractor tank-semitrailer in motion (docs/model.md section 8): a yaw-roll-slosh model of the
//! articulated vehicle of section 3 with one trammel pendulum (section 4) per compartment.
//!
//! - [`params`]: section 3's roll plane plus the yaw-plane, inertia and damping data, and the
//!   longitudinal stations that reproduce section 3's static loads;
//! - [`equations`]: the equations of motion M u' = f(q, u) (section 8.3);
//! - [`exponential`]: the default stepper, ETDRK4 with the stiff linear part exact (section 8.8);
//! - [`model`]: the model (modes `vehicle`, `roll_plane`, `tank`), snapshots, linearisation and
//!   the closed-form linear steady state (sections 8.4-8.5);
//! - [`outputs`]: the outputs table (names, units, accessors).

pub mod equations;
pub mod exponential;
pub mod model;
pub mod outputs;
pub mod params;

pub use equations::{AxleTyres, RollGeometry};
pub use model::{ArticulatedConfig, Inputs, Model, ModelState, Semitrailer, Stepper};
pub use outputs::{output, Outputs, OUTPUTS};
pub use params::{ArticulatedParams, Geometry, YawField, YawPlaneParams, YAW_FIELDS};
