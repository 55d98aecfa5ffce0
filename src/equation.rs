//! Equations as the generated code records them.

use std::fmt;

/// What an equation is. Select equations by kind and by what they belong to
/// ([`Equation::find`]), never by their label text.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum EquationKind {
    /// A kinematic differential equation `q' = f(q, u, t)`, nonlinear, in all the
    /// speeds.
    Kinematic,
    /// A dependent speed, linearised.
    Dependent,
    /// A row of the linear first-order equations `M u' = -C u - K q` in the state
    /// coordinates (the paper's (91)-(92) for the wheelset).
    FirstOrder,
    /// The same row before integrated coordinates are eliminated (the paper's
    /// (86)-(87)).
    BeforeElimination,
    /// A rate relation that was integrated (the paper's (88)).
    RateRelation,
    /// A coordinate's linearised rate (the paper's (96)).
    LinearKinematic,
    /// A state coordinate's rate row `q' = T u + R q`.
    StateRate,
    /// An integrated constraint `q = expression` that eliminated a coordinate (the
    /// paper's (89)).
    Integrated,
    /// A row of `M q'' + C q' + K q = 0`.
    SecondOrder,
    /// The matrix `M`, `C` or `K` whole.
    Matrix,
    /// A row of Kane's equations `M(q) u' = f(q, u, t)`, full nonlinear, written
    /// over the model's `INTERMEDIATES`.
    Nonlinear,
    /// The auxiliary equation of a constraint force (`constraint_force N_L: along l.z
    /// at P;`), one row of `A N = b`, full nonlinear, over the model's
    /// `INTERMEDIATES`; `of` is the force's name.
    ConstraintForce,
}

/// One derived equation, as plain text and LaTeX.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Equation {
    /// What it is.
    pub kind: EquationKind,
    /// The coordinate or speed it belongs to (`"u3"`, `"phi"`), or the matrix
    /// (`"M"`).
    pub of: &'static str,
    /// A readable label, e.g. `"first-order u3"` or `"integrated phi"`.
    pub label: &'static str,
    /// Plain text, exact and whole, e.g. `I1*u3' = -(2*(f22 + a^2*f33)/V + c_psi)*u3 +
    /// ...`. A [`EquationKind::Nonlinear`] equation is written over the model's
    /// `INTERMEDIATES` (written out whole it would be millions of terms).
    pub text: &'static str,
    /// The same in LaTeX.
    pub latex: &'static str,
    /// Plain text over the model's named `INTERMEDIATES` (each a shared or long
    /// subexpression, or a `let` of the model), short enough to read on a screen;
    /// exact too, with the definitions.
    pub short: &'static str,
    /// The same in LaTeX.
    pub short_latex: &'static str,
}

/// A named intermediate quantity that equations are written over (as Autolev's Z
/// variables): a shared or long subexpression, or one of the model's `let`s.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Intermediate {
    /// Its name (`z3`, or the `let`'s).
    pub name: &'static str,
    /// Its definition as text, over the intermediates before it.
    pub text: &'static str,
    /// The same in LaTeX.
    pub latex: &'static str,
}

/// No equation of a kind belongs to what was asked for.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct MissingEquation {
    /// The kind asked for.
    pub kind: EquationKind,
    /// What it should belong to.
    pub of: String,
}

impl fmt::Display for MissingEquation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "the model has no {:?} equation of `{}`",
            self.kind, self.of
        )
    }
}

impl std::error::Error for MissingEquation {}

impl Equation {
    /// The equation of `kind` that belongs to `of`, among a model's `EQUATIONS`.
    ///
    /// ```
    /// use kane::{Equation, EquationKind};
    /// const EQS: [Equation; 1] = [Equation {
    ///     kind: EquationKind::Integrated,
    ///     of: "phi",
    ///     label: "integrated phi",
    ///     text: "phi = lambda*y/a",
    ///     latex: "\\phi = \\frac{\\lambda y}{a}",
    ///     short: "phi = lambda*y/a",
    ///     short_latex: "\\phi = \\frac{\\lambda y}{a}",
    /// }];
    /// assert_eq!(Equation::find(&EQS, EquationKind::Integrated, "phi").unwrap().text, "phi = lambda*y/a");
    /// assert!(Equation::find(&EQS, EquationKind::FirstOrder, "u3").is_err());
    /// ```
    pub fn find<'a>(
        equations: &'a [Equation],
        kind: EquationKind,
        of: &str,
    ) -> Result<&'a Equation, MissingEquation> {
        equations
            .iter()
            .find(|e| e.kind == kind && e.of == of)
            .ok_or_else(|| MissingEquation {
                kind,
                of: of.to_string(),
            })
    }

    /// Every equation of `kind`, in order.
    pub fn all_of(equations: &[Equation], kind: EquationKind) -> impl Iterator<Item = &Equation> {
        equations.iter().filter(move |e| e.kind == kind)
    }
}
