//! # twistcar-perturb
//!
//! Perturbation expansions of the reduced equations in the input amplitude ε, to any order,
//! computed by the engine: the input series is substituted into the derived functions of φ, the
//! equations are expanded and solved order by order, and every order is integrated in closed
//! form. Coefficients are Poisson series in t over rational functions of (α, β, v0).
//!
//! The driven shape oscillates about an [`OperatingAngle`]: 0 and π (the paper's two
//! configurations), or any angle with rational cosine and sine, about which a steered vehicle's
//! base motion is a circle; or a symbolic one, through its half-angle tangent T0 = tan(s0/2)
//! ([`about_symbolic_angle`]). The ε² (and ε⁴) mean motion under any gait or torque waveform is
//! derived as an exact quadratic (quartic) form in its Fourier coefficients.
//!
//! The entry point is one [`Problem`] (the model, what drives its shapes, the operating angle,
//! the order, the parameter point, the initial values, the mode) and [`expand`]: the algorithm is
//! chosen in one place ([`Route::of`]: the paper's (v, u) reduction for a model of its form under
//! the sine about 0 or π, the general reduction otherwise), its cost class is told before any
//! work ([`Plan::kind`]), and a symbolic result names the factors of its denominators that vanish
//! inside the parameters' domains ([`conditions`]). The general reduction's expansion is
//! [`expand_general`], driven by a [`Drive`] (gaits of one or several shapes, or torques on one
//! or several, the other shapes held), whose free velocities start at [`InitialValues`] (exact
//! polynomials in ε: the ε^k part starts order k).
//!
//! It owns: inputs as series, the order-by-order solution, derived analysis of the series. It
//! must not know the model's mechanics (it receives [`twistcar_model::ReducedEquations`], or
//! for any model file [`twistcar_model::GeneralReduction`]), integration, or code generation.

#![warn(missing_docs)]
mod analysis;
mod angle;
mod averaging;
mod conditions;
mod exact_matrix;
mod flow;
mod gait;
mod gait_form;
mod gait_form4;
mod gait_series;
mod general_angle;
mod general_drive;
mod general_torque;
mod growing;
mod images;
mod initial;
mod integral_constant;
mod linear_flow;
mod modular_angle;
mod operating_angle;
mod problem;
mod real_forms;
mod reduced_speed;
mod relaxed;
mod series;
mod steady_flow;
mod surd;
mod symbolic_angle;
mod terms;
mod torque;

pub use analysis::{factor_signs, mean_rate, secular_terms, stationary, FactorSign, Stationary};
pub use angle::{
    expand_angle, expand_angle_from, expand_angle_in, expand_angle_speed_in, AngleExpansion, Configuration, V0,
};
pub use averaging::{mean_speed, slow_dynamics, table2, vbar_polynomial_text, PowerLaw, SlowDynamics, VBAR};
pub use conditions::{conditions, Condition};
pub use flow::{FlowError, SteadyConvention};
pub use gait::{
    square_series, square_truncation, triangle_series, triangle_truncation, waveform_text, Gait, GaitError,
    MAX_GAIT_HARMONIC, MAX_GAIT_TERM_PRODUCTS, MAX_GAIT_TEXT,
};
pub use gait_form::{
    gait_quadratic_form, gait_quadratic_form_shapes, torque_quadratic_form, torque_quadratic_form_shapes,
    GaitQuadraticForm, MeanMeasure,
};
pub use gait_form4::{
    gait_quartic_form, gait_quartic_form_shapes, torque_quartic_form, GaitQuarticForm, MAX_QUARTIC_HARMONICS,
};
pub use general_angle::{
    expand_general_angle, expand_general_angle_at, expand_general_gait, expand_general_gait_at, expand_general_gaits,
    GeneralExpansion, GeneralExpansionError, GeneralInput, ShapeMotion, VX0,
};
pub use general_drive::{expand_general, expand_general_steady, Drive};
pub use general_torque::{expand_general_torque, expand_general_torque_at, expand_general_torque_gait};
pub use initial::{InitialValueError, InitialValues};
pub use linear_flow::{LinearFlow, LinearFlowError};
pub use modular_angle::expand_angle_modular;
pub use operating_angle::{AngleError, OperatingAngle};
pub use problem::{
    expand, is_kinematic, with_reduced_speed, Expansion, ExpansionKind, Input, Plan, Problem, ProblemError, Route,
    Solution, MAX_HARMONIC_REACH,
};
pub use real_forms::{ComplexRates, RealFormError, RealForms, RealSeries, RealTerm};
pub use reduced_speed::ReducedSpeed;
pub use series::{
    angle_input_series, at_point, canonical, eval_polynomial, eval_shape, gait_input_series, taylor_in_x,
    time_derivative, time_integral, Coeff, ExpansionCoeff, Series, SeriesOver, TimeSeries,
};
pub use steady_flow::{SteadyFlow, SteadyFlowError};
pub use surd::{rational_sqrt, sqrt_within, Surd, SurdField, SQRT_D};
pub use symbolic_angle::{
    about_symbolic_angle, half_angle_tangent, symbolic_cos_sin, ExpansionAngle, HALF_ANGLE_TANGENT,
};
pub use terms::{
    latex_name, real_series_latex, real_series_latex_named, real_series_text, series_latex, series_terms, series_text,
    Term,
};
pub use torque::{
    expand_torque, expand_torque_at, expand_torque_in, linearize, ExpansionError, Linearization, TorqueExpansion,
    TorqueMode,
};
