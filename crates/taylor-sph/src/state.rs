//! The state of the bar at one time: the unknowns and internal variables at the
//! real particles.

/// The fields at the real particles at time `time`, after `step` steps. The
/// integrator is separate: a state can be saved and restored.
#[derive(Debug, Clone, PartialEq)]
pub struct BarState {
    /// Number of steps taken.
    pub step: u64,
    /// Time of the state (s).
    pub time: f64,
    /// Stress sigma (Pa, tension positive).
    pub sigma: Vec<f64>,
    /// Velocity v (m/s).
    pub velocity: Vec<f64>,
    /// Total strain eps (eps_t = v_x).
    pub eps: Vec<f64>,
    /// Accumulated viscoplastic strain kappa.
    pub kappa: Vec<f64>,
    /// Damage D in [0, 1]; it scales the wave modulus E (1 - D) of eq. 14.
    pub damage: Vec<f64>,
    /// Whether each particle has failed (D = 1, no stress, material state frozen).
    pub failed: Vec<bool>,
}

impl BarState {
    /// The state at t = 0 with all fields zero on `n` particles.
    pub fn zeros(n: usize) -> Self {
        Self {
            step: 0,
            time: 0.0,
            sigma: vec![0.0; n],
            velocity: vec![0.0; n],
            eps: vec![0.0; n],
            kappa: vec![0.0; n],
            damage: vec![0.0; n],
            failed: vec![false; n],
        }
    }
}
