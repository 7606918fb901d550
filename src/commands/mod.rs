//! One module per subcommand.

pub mod animate;
pub mod braking;
pub mod demo;
pub mod derivative;
pub mod diagram;
pub mod examples;
pub mod explore;
pub mod fmu;
pub mod friction;
pub mod kinematics;
pub mod limits;
pub mod loads;
pub mod models;
pub mod performance;
pub mod plot;
pub mod relative_motion;
pub mod simulate;
pub mod sink;
pub mod statics_common;
pub mod steering;
pub mod sweep;
pub mod tire;
pub mod transform;
pub mod understeer;
pub mod vehicles;
pub mod wheel;
