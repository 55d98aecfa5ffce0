//! Equations as the generated code records them.

/// One derived equation, as plain text and LaTeX, with a label saying which it is
/// (for the wheelset, the paper's equation number where there is one).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Equation {
    /// What the equation is, e.g. `"first-order u3"` or `"integrated phi"`.
    pub label: &'static str,
    /// Plain text, e.g. `I1*u3' = -(2*(f22 + a^2*f33)/V + c_psi)*u3 + ...`.
    pub text: &'static str,
    /// The same in LaTeX.
    pub latex: &'static str,
}
