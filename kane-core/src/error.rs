//! Typed errors of the symbolic engine.

use std::fmt;

/// What can go wrong in a symbolic operation. Messages print the offending expression.
#[derive(Clone, Debug, PartialEq)]
pub enum Error {
    /// Division by an expression that is identically zero.
    DivisionByZero {
        /// The expression that was divided (or inverted).
        expr: String,
    },
    /// A linear system whose matrix is singular.
    SingularSystem {
        /// The unknowns whose column had no usable pivot.
        unknowns: Vec<String>,
        /// The rank found.
        rank: usize,
    },
    /// A linear system given with inconsistent sizes.
    ShapeMismatch {
        /// What was expected.
        expected: String,
        /// What was given.
        found: String,
    },
    /// A symbol name that is not declared in the context.
    UnknownSymbol {
        /// The name.
        name: String,
    },
    /// A symbol declared twice with different roles.
    SymbolRoleConflict {
        /// The name.
        name: String,
    },
    /// A symbol that has no value in an evaluation.
    UnboundSymbol {
        /// The name.
        name: String,
    },
    /// An expression that is not a polynomial in the requested symbols.
    NotPolynomial {
        /// The offending subexpression.
        expr: String,
        /// The symbol it is not polynomial in.
        symbol: String,
    },
    /// An expression that is not linear (affine) in the requested symbols.
    NotLinear {
        /// The offending term.
        term: String,
        /// The symbols it should be linear in.
        symbols: Vec<String>,
    },
    /// A series expansion about a point where the function is not analytic, e.g.
    /// `1/x` or `sqrt(x)` expanded about `x = 0`.
    NotAnalytic {
        /// The offending subexpression.
        expr: String,
    },
    /// The square root of a negative number.
    NegativeSqrt {
        /// The number.
        expr: String,
    },
    /// An integer exponent that does not fit in `i32`.
    ExponentOverflow {
        /// The expression raised to it.
        expr: String,
    },
    /// An exact number beyond the engine's bound on sizes (see
    /// [`MAX_NUMBER_BITS`](crate::MAX_NUMBER_BITS)).
    NumberTooLarge {
        /// What was being computed.
        expr: String,
    },
    /// A number that has no finite `f64` value (too large for `f64`), where code or
    /// a numeric value is made of it.
    NotFinite {
        /// The expression.
        expr: String,
    },
    /// A generated function was given a NaN or an infinity.
    NotFiniteInput {
        /// The parameter or argument.
        name: String,
        /// Its value.
        value: f64,
    },
    /// A generated function computed a NaN or an infinity from finite inputs (a
    /// division by a parameter that is zero, say).
    NotFiniteResult {
        /// What: the function and the entry, with the inputs that matter.
        what: String,
    },
    /// A mass matrix that is singular, or too ill-conditioned to solve with, at a
    /// state (a bicycle whose steer passes 90 degrees, say).
    SingularMass {
        /// The reciprocal condition estimate found (see
        /// [`runtime::RCOND_MIN`](crate::runtime::RCOND_MIN)).
        rcond: f64,
        /// The state (or, for a linear mass matrix, the parameters), by name.
        state: Vec<(String, f64)>,
    },
    /// The auxiliary equations of the constraint forces are singular, or too
    /// ill-conditioned to solve, at a state: the declared directions do not determine
    /// the forces (two normal forces along one direction through one body, say).
    SingularConstraintForces {
        /// The reciprocal condition estimate found (see
        /// [`runtime::RCOND_MIN`](crate::runtime::RCOND_MIN)).
        rcond: f64,
        /// The state, by name.
        state: Vec<(String, f64)>,
    },
    /// Constraint forces asked for in a model that declares none.
    NoConstraintForces,
    /// A symbol handle or id that belongs to another context.
    ForeignHandle {
        /// Description of the handle.
        what: String,
    },
    /// A frame handle or name that is not in the frame tree.
    UnknownFrame {
        /// The handle or name.
        what: String,
    },
    /// A name declared twice.
    DuplicateName {
        /// The name.
        name: String,
    },
    /// A failure inside the engine that indicates a bug; please report it.
    Internal {
        /// What went wrong.
        what: String,
    },
    /// A truncation group with no symbols or the same symbol in two groups.
    BadTruncation {
        /// What is wrong.
        reason: String,
    },
    /// A point whose velocity is needed (a force acts there, or it carries mass) but
    /// which has neither a position nor a declared velocity.
    NoVelocity {
        /// The point's name.
        point: String,
    },
    /// Coordinates whose time derivatives the declared speeds do not determine.
    UndeterminedRates {
        /// The coordinates left without a kinematic differential equation.
        coordinates: Vec<String>,
    },
    /// A declared velocity or angular velocity that contradicts the others.
    InconsistentKinematics {
        /// The relation that is not satisfied, as `lhs = rhs` text.
        relation: String,
    },
    /// The operating point is not an equilibrium: an equation keeps a term of order
    /// zero in the small quantities.
    NotEquilibrium {
        /// The equation (the independent speed it belongs to).
        equation: String,
        /// The zeroth-order residual.
        residual: String,
    },
    /// Text that does not parse as an expression.
    Parse {
        /// The text.
        text: String,
        /// Byte offset of the problem.
        offset: usize,
        /// What was expected there.
        expected: String,
    },
    /// A model declaration that cannot be derived as it stands.
    BadModel {
        /// What is wrong and what to declare instead.
        reason: String,
    },
    /// A function called with the wrong number of arguments.
    Arity {
        /// The function.
        function: String,
        /// How many it takes.
        expected: usize,
        /// How many it was given.
        found: usize,
    },
    /// A function argument outside its domain, known without evaluation (the
    /// logarithm of a negative number, a negative dead-band width).
    Domain {
        /// The function.
        function: String,
        /// What is wrong.
        reason: String,
    },
    /// A user's function without a derivative in an argument it must be
    /// differentiated in (to linearise, or for the time derivative of a velocity).
    NoDerivative {
        /// The function.
        function: String,
        /// The argument's index (from 0).
        argument: usize,
    },
    /// No small quantities are declared, so there is nothing to linearise about.
    NoSmallQuantities,
    /// An independent speed that is in no group of small quantities.
    NotSmall {
        /// The speed.
        speed: String,
    },
    /// An operating value that is not a constant: it involves a coordinate, a speed or
    /// the time.
    OperatingValueNotConstant {
        /// The coordinate or speed given the value.
        symbol: String,
        /// What the value depends on.
        depends_on: Vec<String>,
    },
    /// A configuration constraint that involves speeds or coordinate rates.
    ConstraintWithSpeeds {
        /// The constraint's label.
        constraint: String,
        /// The speeds and rates it involves.
        speeds: Vec<String>,
    },
    /// A velocity constraint that is not affine in the speeds and rates.
    ConstraintNotLinear {
        /// The constraint's label.
        constraint: String,
        /// The offending term.
        term: String,
    },
    /// A velocity constraint that involves no speed (and no coordinate rate).
    ConstraintWithoutSpeeds {
        /// The constraint's label.
        constraint: String,
        /// Its velocity form, which involves no speed.
        velocity_form: String,
        /// True when it was declared as a velocity constraint (a relation among
        /// coordinates is then a configuration constraint instead).
        declared_velocity: bool,
    },
    /// The number of dependent speeds is not the number of constraints.
    ConstraintCount {
        /// The constraint labels, in order.
        constraints: Vec<String>,
        /// The dependent speeds.
        dependent: Vec<String>,
        /// Every speed, in order.
        speeds: Vec<String>,
    },
    /// A constraint whose velocity form is a combination of earlier ones: it adds
    /// nothing and leaves a dependent speed undetermined.
    RedundantConstraint {
        /// The redundant constraint.
        constraint: String,
        /// The earlier constraints it repeats.
        repeats: Vec<String>,
    },
    /// The two linearisation routes gave different equations (a bug in the engine).
    RoutesDisagree {
        /// The independent speed of the equation.
        equation: String,
        /// Their difference.
        difference: String,
    },
    /// The linear equations have no second-order form `M q'' + C q' + K q = 0`.
    NoSecondOrder {
        /// Why not, one entry per obstacle.
        obstacles: Vec<crate::mechanics::Obstacle>,
    },
    /// A body's inertia given in a frame that turns relative to the body (and the
    /// dyadic is not symmetric about that turn): its nonlinear equations would be
    /// wrong.
    InertiaNotFixed {
        /// The body.
        body: String,
        /// The frame the inertia was given in.
        frame: String,
        /// The body's own frame.
        body_frame: String,
    },
    /// A rotation by direction cosines whose cosine and sine do not satisfy
    /// `c^2 + s^2 = 1`.
    BadRotation {
        /// The frame.
        frame: String,
        /// `c^2 + s^2 - 1`, as text.
        residual: String,
    },
    /// A series about the operating point where a function has a kink or a jump
    /// (`abs(x)` at `x = 0`): its linearisation is not defined there.
    Kink {
        /// The call, as text.
        expr: String,
        /// The expression that vanishes at the operating point.
        at: String,
    },
}

/// `a = 1, b = 2`.
fn named_values(values: &[(String, f64)]) -> String {
    values
        .iter()
        .map(|(n, v)| format!("{n} = {v}"))
        .collect::<Vec<_>>()
        .join(", ")
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::DivisionByZero { expr } => {
                write!(
                    f,
                    "division by an expression that is identically zero: {expr}"
                )
            }
            Error::SingularSystem { unknowns, rank } => write!(
                f,
                "singular linear system (rank {rank}): no pivot for {}",
                unknowns.join(", ")
            ),
            Error::ShapeMismatch { expected, found } => {
                write!(f, "shape mismatch: expected {expected}, found {found}")
            }
            Error::UnknownSymbol { name } => write!(f, "unknown symbol `{name}`"),
            Error::SymbolRoleConflict { name } => {
                write!(f, "symbol `{name}` is already declared with another role")
            }
            Error::UnboundSymbol { name } => write!(f, "no value given for symbol `{name}`"),
            Error::NotPolynomial { expr, symbol } => {
                write!(f, "expression is not polynomial in `{symbol}`: {expr}")
            }
            Error::NotLinear { term, symbols } => write!(
                f,
                "expression is not linear in {}: offending term {term}",
                symbols.join(", ")
            ),
            Error::NotAnalytic { expr } => write!(
                f,
                "cannot expand about the operating point: {expr} is not analytic there"
            ),
            Error::NegativeSqrt { expr } => write!(f, "square root of a negative number: {expr}"),
            Error::ExponentOverflow { expr } => {
                write!(f, "integer exponent overflows i32 in a power of {expr}")
            }
            Error::NumberTooLarge { expr } => write!(
                f,
                "an exact number beyond {} bits in {expr}: keep exponents and numbers smaller",
                crate::MAX_NUMBER_BITS
            ),
            Error::NotFinite { expr } => write!(
                f,
                "{expr} has no finite f64 value (it is too large for f64)"
            ),
            Error::NotFiniteInput { name, value } => {
                write!(f, "`{name}` is {value}: every input must be finite")
            }
            Error::NotFiniteResult { what } => write!(f, "not finite: {what}"),
            Error::SingularMass { rcond, state } => write!(
                f,
                "the mass matrix is singular (reciprocal condition estimate {rcond:e}, below \
                 {:e}) at {}",
                crate::runtime::RCOND_MIN,
                named_values(state)
            ),
            Error::SingularConstraintForces { rcond, state } => write!(
                f,
                "the constraint forces are not determined (their auxiliary equations have \
                 reciprocal condition estimate {rcond:e}, below {:e}) at {}: give each \
                 constraint force a direction its body can move along independently of the \
                 others",
                crate::runtime::RCOND_MIN,
                named_values(state)
            ),
            Error::NoConstraintForces => write!(
                f,
                "the model declares no constraint force: declare one with \
                 `constraint_force N_L: along l.z at P;`"
            ),
            Error::ForeignHandle { what } => write!(f, "{what} does not belong to this context"),
            Error::UnknownFrame { what } => write!(f, "unknown {what}"),
            Error::DuplicateName { name } => write!(f, "`{name}` is declared twice"),
            Error::Internal { what } => write!(f, "internal error in kane-core (a bug): {what}"),
            Error::BadTruncation { reason } => write!(f, "bad truncation orders: {reason}"),
            Error::NoVelocity { point } => write!(
                f,
                "point `{point}` has no velocity: give it a position or declare its velocity"
            ),
            Error::UndeterminedRates { coordinates } => write!(
                f,
                "the declared speeds do not determine the rates of {}: declare each rate, \
                 or an angular velocity or velocity that involves it",
                coordinates.join(", ")
            ),
            Error::InconsistentKinematics { relation } => write!(
                f,
                "declared kinematics are inconsistent: {relation} does not hold"
            ),
            Error::NotEquilibrium { equation, residual } => write!(
                f,
                "the operating point is not an equilibrium: the equation of `{equation}` \
                 keeps the residual {residual}"
            ),
            Error::BadModel { reason } => write!(f, "bad model: {reason}"),
            Error::Arity {
                function,
                expected,
                found,
            } => write!(
                f,
                "`{function}` takes {expected} argument{}, found {found}",
                if *expected == 1 { "" } else { "s" }
            ),
            Error::Domain { function, reason } => {
                write!(f, "`{function}` outside its domain: {reason}")
            }
            Error::NoDerivative { function, argument } => write!(
                f,
                "`{function}` has no derivative in its argument {}: declare one",
                argument + 1
            ),
            Error::NoSmallQuantities => write!(
                f,
                "no small quantities are declared: declare the states (and any small \
                 parameter) to linearise about"
            ),
            Error::NotSmall { speed } => write!(
                f,
                "independent speed `{speed}` is not small: add it to a group of small \
                 quantities (give it an operating value if it is not zero there)"
            ),
            Error::OperatingValueNotConstant { symbol, depends_on } => write!(
                f,
                "the operating value of `{symbol}` involves {}: an operating value is a \
                 constant of the parameters",
                depends_on.join(", ")
            ),
            Error::ConstraintWithSpeeds { constraint, speeds } => write!(
                f,
                "configuration constraint `{constraint}` involves {}: a configuration \
                 constraint relates only coordinates, parameters and time",
                speeds.join(", ")
            ),
            Error::ConstraintNotLinear { constraint, term } => write!(
                f,
                "constraint `{constraint}` is not linear in the speeds: offending term {term}"
            ),
            Error::ConstraintWithoutSpeeds {
                constraint,
                velocity_form,
                ..
            } => write!(
                f,
                "constraint `{constraint}` involves no speed ({velocity_form} = 0)"
            ),
            Error::ConstraintCount {
                constraints,
                dependent,
                ..
            } => write!(
                f,
                "{} constraints but {} dependent speeds: each constraint determines one \
                 dependent speed",
                constraints.len(),
                dependent.len()
            ),
            Error::RedundantConstraint {
                constraint,
                repeats,
            } => write!(
                f,
                "constraint `{constraint}` repeats {}: remove it",
                repeats
                    .iter()
                    .map(|r| format!("`{r}`"))
                    .collect::<Vec<_>>()
                    .join(" and ")
            ),
            Error::RoutesDisagree {
                equation,
                difference,
            } => write!(
                f,
                "internal error in kane-core (a bug): the two linearisation routes disagree \
                 in the equation of `{equation}` by {difference}"
            ),
            Error::NoSecondOrder { obstacles } => write!(
                f,
                "no second-order form: {}",
                obstacles
                    .iter()
                    .map(ToString::to_string)
                    .collect::<Vec<_>>()
                    .join("; ")
            ),
            Error::InertiaNotFixed {
                body,
                frame,
                body_frame,
            } => write!(
                f,
                "the inertia of body `{body}` is given in frame `{frame}`, which turns \
                 relative to the body, and the dyadic is not symmetric about that turn: give \
                 it in `{body_frame}` or a frame fixed in the body"
            ),
            Error::BadRotation { frame, residual } => write!(
                f,
                "the cosine and sine of frame `{frame}` do not satisfy c^2 + s^2 = 1 \
                 (c^2 + s^2 - 1 = {residual})"
            ),
            Error::Kink { expr, at } => write!(
                f,
                "`{expr}` has a kink at the operating point ({at} = 0 there): its \
                 linearisation is not defined"
            ),
            Error::Parse {
                text,
                offset,
                expected,
            } => write!(
                f,
                "cannot parse `{text}` at byte {offset}: expected {expected}"
            ),
        }
    }
}

impl std::error::Error for Error {}

/// Result of the symbolic engine.
pub type Result<T> = std::result::Result<T, Error>;
