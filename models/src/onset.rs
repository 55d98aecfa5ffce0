//! The mode at the onset of instability: the eigenvector of the state matrix for the
//! critical root, at the critical speed, on chosen states.

use kane::LinearModel;
use kane::core::analysis::Complex;
use kane::core::analysis::{AnalysisError, Crossing, mode_shape};

/// One state's part in the mode at onset.
#[derive(Clone, Copy, Debug)]
pub struct Component {
    /// The state's name (as in `STATE_NAMES`).
    pub state: &'static str,
    /// The complex amplitude, normalised so that the largest reported one is `1 + 0i`.
    pub amplitude: Complex<f64>,
}

impl Component {
    /// Magnitude of the normalised amplitude (1 for the dominant state).
    pub fn magnitude(&self) -> f64 {
        self.amplitude.norm()
    }

    /// Phase relative to the dominant state, in degrees in (-180, 180].
    pub fn phase_deg(&self) -> f64 {
        self.amplitude.arg().to_degrees()
    }
}

/// The mode at onset on `states` (names of states of `model`, e.g. its displacement
/// coordinates), normalised so that the largest of them is `1 + 0i`, dominant first
/// in the order given.
///
/// Errors: a name that is not a state or a mode that moves none of them gives
/// [`AnalysisError::InvalidOption`]; the state matrix
/// and eigenvector errors are passed on.
pub fn onset_mode<M: LinearModel>(
    model: &M,
    crossing: &Crossing,
    states: &[&'static str],
) -> Result<Vec<Component>, AnalysisError> {
    let names = model.state_names();
    let mut index = Vec::with_capacity(states.len());
    for s in states {
        let i = names
            .iter()
            .position(|n| n == s)
            .ok_or_else(|| AnalysisError::InvalidOption {
                what: format!(
                    "`{s}` is not a state of the model (states: {})",
                    names.join(", ")
                ),
            })?;
        index.push(i);
    }
    let a = model.state_matrix_dyn(crossing.speed)?;
    let v = mode_shape(&a, crossing.eigenvalue)?;
    let mut pivot = Complex::new(0.0, 0.0);
    for &i in &index {
        if v[i].norm() > pivot.norm() {
            pivot = v[i];
        }
    }
    if pivot.norm() == 0.0 {
        return Err(AnalysisError::InvalidOption {
            what: format!(
                "the mode at onset does not move any of {}",
                states.join(", ")
            ),
        });
    }
    Ok(states
        .iter()
        .zip(index)
        .map(|(s, i)| Component {
            state: s,
            amplitude: v[i] / pivot,
        })
        .collect())
}
