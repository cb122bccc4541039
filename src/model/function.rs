//! OpenSim's one-argument `Function` types, evaluated exactly as OpenSim 4.6 evaluates them.
//!
//! Each type follows the object that OpenSim's `createSimTKFunction()` hands to Simbody:
//!
//! | type | evaluated by | derivatives | outside the x range |
//! |---|---|---|---|
//! | `Constant` | `SimTK::Function::Constant` | all 0 | - |
//! | `LinearFunction` | `SimTK::Function::Linear` | slope, then 0 | - |
//! | `PolynomialFunction` | `SimTK::Function::Polynomial` (highest order first) | exact | - |
//! | `SimmSpline` (also `NaturalCubicSpline`, `natCubicSpline`) | OpenSim's own cubic | orders 1, 2 only | linear with the end slope, 2nd derivative 0 |
//! | `GCVSpline` | `SimTK::Spline` from `SplineFitter` (Woltring's GCVSPL) | any (0 from order `2*half_order`) | the natural spline's polynomial of degree `half_order - 1` |
//! | `PiecewiseLinearFunction` | OpenSim's own | slope, then 0 | linear with the end segment's slope |
//! | `PiecewiseConstantFunction` | OpenSim's own | all 0 (also at the jumps) | the end values |
//! | `MultiplierFunction` | inner function times `scale` | scaled | as the inner function |
//! | `Sine` | OpenSim's own | any | - |
//! | `StepFunction` | `SimTK::Function::Step` | orders 1..3 | the end values |
//!
//! OpenSim 4.x reads `NaturalCubicSpline` and `natCubicSpline` elements as `SimmSpline`
//! (`Object::renameType`), so they parse to [`Function::SimmSpline`].
//!
//! The arithmetic mirrors OpenSim/Simbody operation by operation (same formulas, same order of
//! operations, same interval searches, same tolerances `TINY_NUMBER` = 1e-7 and
//! `ROUNDOFF_ERROR` = 2e-13), so results agree with OpenSim to the last bit on the same libm.

use roxmltree::Node;

use crate::model::error::{ModelError, ModelErrorKind};
use crate::model::xml;

/// `TINY_NUMBER` of OpenSim's `SimmMacros.h`: the smallest knot spacing splines use.
const TINY_NUMBER: f64 = 0.0000001;
/// `ROUNDOFF_ERROR` of OpenSim's `SimmMacros.h`: abscissae this close to an end knot are "at" it.
const ROUNDOFF_ERROR: f64 = 0.0000000000002;
/// Largest `half_order` accepted for a GCVSpline (Simbody's stack buffer size for `splder`).
pub const MAX_GCV_HALF_ORDER: usize = 32;

/// Element names of the supported function types.
const SUPPORTED_TAGS: &[&str] = &[
    "Constant",
    "LinearFunction",
    "PolynomialFunction",
    "SimmSpline",
    "NaturalCubicSpline",
    "natCubicSpline",
    "GCVSpline",
    "PiecewiseLinearFunction",
    "PiecewiseConstantFunction",
    "MultiplierFunction",
    "Sine",
    "StepFunction",
];

/// OpenSim function types that are known but not supported here.
const KNOWN_UNSUPPORTED_TAGS: &[&str] = &[
    "MultivariatePolynomialFunction",
    "ExpressionBasedFunction",
    "SmoothSegmentedFunction",
    "ActiveForceLengthCurve",
    "FiberForceLengthCurve",
    "ForceVelocityCurve",
    "ForceVelocityInverseCurve",
    "TendonForceLengthCurve",
];

const SUPPORTED_HINT: &str =
    "supported functions: Constant, LinearFunction, PolynomialFunction, SimmSpline \
     (NaturalCubicSpline), GCVSpline, PiecewiseLinearFunction, PiecewiseConstantFunction, \
     MultiplierFunction, Sine, StepFunction";

/// A one-argument OpenSim function with precomputed coefficients.
#[derive(Debug, Clone, PartialEq)]
pub enum Function {
    /// `Constant`: `value`.
    Constant(f64),
    /// `LinearFunction`: `slope * x + intercept` (OpenSim's `coefficients` are slope, intercept).
    Linear { slope: f64, intercept: f64 },
    /// `PolynomialFunction`: coefficients from the highest order down to the constant term.
    Polynomial(Vec<f64>),
    /// `SimmSpline` (and the old names `NaturalCubicSpline`, `natCubicSpline`).
    SimmSpline(SimmSpline),
    /// `GCVSpline`.
    GcvSpline(GcvSpline),
    /// `PiecewiseLinearFunction`.
    PiecewiseLinear(PiecewiseLinear),
    /// `PiecewiseConstantFunction`.
    PiecewiseConstant(PiecewiseConstant),
    /// `MultiplierFunction`: `scale * inner(x)`.
    Multiplier { inner: Box<Function>, scale: f64 },
    /// `Sine`: `amplitude * sin(omega * x + phase) + offset`.
    Sine {
        amplitude: f64,
        omega: f64,
        phase: f64,
        offset: f64,
    },
    /// `StepFunction`: a quintic smooth step.
    Step(Step),
}

// ---------------------------------------------------------------------------------------------
// Shared helpers
// ---------------------------------------------------------------------------------------------

#[inline]
fn equal_within_error(a: f64, b: f64) -> bool {
    (a - b).abs() <= ROUNDOFF_ERROR
}

/// The bisection OpenSim's SimmSpline / PiecewiseLinear / PiecewiseConstant use to find `k` with
/// `x[k] <= a <= x[k+1]` (at an interior knot it may return either neighbouring interval, exactly
/// as OpenSim does). `a` must lie within `[x[0], x[n-1]]`; the `k + 1 < n` guard only matters
/// for NaN, where OpenSim reads past the array.
#[inline]
fn osim_interval(x: &[f64], a: f64) -> usize {
    let n = x.len();
    let (mut i, mut j) = (0usize, n);
    loop {
        let k = (i + j) / 2;
        if a < x[k] {
            j = k;
        } else if k + 1 < n && a > x[k + 1] {
            i = k;
        } else {
            return k;
        }
    }
}

fn invalid(msg: impl Into<String>) -> ModelError {
    ModelError::new(ModelErrorKind::Invalid, msg)
}

/// Checks the knot data common to all x/y functions.
fn check_xy(type_name: &str, x: &[f64], y: &[f64], min_points: usize) -> Result<(), ModelError> {
    if x.len() != y.len() {
        return Err(invalid(format!(
            "{type_name}: x has {} values but y has {}; they must have the same length",
            x.len(),
            y.len()
        )));
    }
    if x.len() < min_points {
        return Err(invalid(format!(
            "{type_name} needs at least {min_points} points, found {}",
            x.len()
        )));
    }
    for (name, v) in [("x", x), ("y", y)] {
        if let Some(i) = v.iter().position(|t| !t.is_finite()) {
            return Err(invalid(format!(
                "{type_name}: {name}[{i}] = {} is not finite",
                v[i]
            )));
        }
    }
    if let Some(i) = (1..x.len()).find(|&i| x[i] <= x[i - 1]) {
        return Err(invalid(format!(
            "{type_name}: x must be strictly increasing, but x[{i}] = {} is not greater than x[{}] = {}",
            x[i],
            i - 1,
            x[i - 1]
        ))
        .with_hint("sort the points by x and remove duplicate abscissae"));
    }
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// SimmSpline
// ---------------------------------------------------------------------------------------------

/// OpenSim's `SimmSpline`: an interpolating cubic spline whose end conditions match the third
/// derivative at each end to that of the cubic through the four end points (Forsythe, Malcolm &
/// Moler), so it reproduces cubics; with 3 points the end conditions give a parabola-like fit,
/// with 2 points a straight line. Outside the knots it continues linearly with the end slope.
#[derive(Debug, Clone, PartialEq)]
pub struct SimmSpline {
    x: Vec<f64>,
    y: Vec<f64>,
    b: Vec<f64>,
    c: Vec<f64>,
    d: Vec<f64>,
}

impl SimmSpline {
    /// Builds the spline (at least 2 points, x strictly increasing, all finite).
    pub fn new(x: Vec<f64>, y: Vec<f64>) -> Result<SimmSpline, ModelError> {
        check_xy("SimmSpline", &x, &y, 2)?;
        let (b, c, d) = simm_coefficients(&x, &y);
        Ok(SimmSpline { x, y, b, c, d })
    }

    pub fn x(&self) -> &[f64] {
        &self.x
    }

    pub fn y(&self) -> &[f64] {
        &self.y
    }

    fn derivs(&self, a: f64) -> [f64; 3] {
        let (x, y, b, c, d) = (&self.x, &self.y, &self.b, &self.c, &self.d);
        let n = x.len();
        if a.is_nan() {
            return [f64::NAN; 3];
        }
        if a < x[0] {
            return [y[0] + (a - x[0]) * b[0], b[0], 0.0];
        } else if a > x[n - 1] {
            return [y[n - 1] + (a - x[n - 1]) * b[n - 1], b[n - 1], 0.0];
        }
        if equal_within_error(a, x[0]) {
            return [y[0], b[0], 2.0 * c[0]];
        } else if equal_within_error(a, x[n - 1]) {
            return [y[n - 1], b[n - 1], 2.0 * c[n - 1]];
        }
        let k = if n < 3 { 0 } else { osim_interval(x, a) };
        let dx = a - x[k];
        [
            y[k] + dx * (b[k] + dx * (c[k] + dx * d[k])),
            b[k] + dx * (2.0 * c[k] + 3.0 * dx * d[k]),
            2.0 * c[k] + 6.0 * dx * d[k],
        ]
    }
}

/// `SimmSpline::calcCoefficients`, step by step.
fn simm_coefficients(x: &[f64], y: &[f64]) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let n = x.len();
    let mut b = vec![0.0; n];
    let mut c = vec![0.0; n];
    let mut d = vec![0.0; n];
    if n == 2 {
        let t = TINY_NUMBER.max(x[1] - x[0]);
        b[0] = (y[1] - y[0]) / t;
        b[1] = b[0];
        return (b, c, d);
    }
    let nm1 = n - 1;
    let nm2 = n - 2;

    // Tridiagonal system: b = diagonal, d = off-diagonal, c = right-hand side.
    d[0] = TINY_NUMBER.max(x[1] - x[0]);
    c[1] = (y[1] - y[0]) / d[0];
    for i in 1..nm1 {
        d[i] = TINY_NUMBER.max(x[i + 1] - x[i]);
        b[i] = 2.0 * (d[i - 1] + d[i]);
        c[i + 1] = (y[i + 1] - y[i]) / d[i];
        c[i] = c[i + 1] - c[i];
    }

    // End conditions: third derivatives at the ends from divided differences.
    b[0] = -d[0];
    b[nm1] = -d[nm2];
    c[0] = 0.0;
    c[nm1] = 0.0;
    if n > 3 {
        let d31 = TINY_NUMBER.max(x[3] - x[1]);
        let d20 = TINY_NUMBER.max(x[2] - x[0]);
        let d1 = TINY_NUMBER.max(x[nm1] - x[n - 3]);
        let d2 = TINY_NUMBER.max(x[nm2] - x[n - 4]);
        let d30 = TINY_NUMBER.max(x[3] - x[0]);
        let d3 = TINY_NUMBER.max(x[nm1] - x[n - 4]);
        c[0] = c[2] / d31 - c[1] / d20;
        c[nm1] = c[nm2] / d1 - c[n - 3] / d2;
        c[0] = c[0] * d[0] * d[0] / d30;
        c[nm1] = -c[nm1] * d[nm2] * d[nm2] / d3;
    }

    // Forward elimination.
    for i in 1..n {
        let t = d[i - 1] / b[i - 1];
        b[i] -= t * d[i - 1];
        c[i] -= t * c[i - 1];
    }

    // Back substitution.
    c[nm1] /= b[nm1];
    for j in 0..nm1 {
        let i = nm2 - j;
        c[i] = (c[i] - d[i] * c[i + 1]) / b[i];
    }

    // Polynomial coefficients.
    b[nm1] = (y[nm1] - y[nm2]) / d[nm2] + d[nm2] * (c[nm2] + 2.0 * c[nm1]);
    for i in 0..nm1 {
        b[i] = (y[i + 1] - y[i]) / d[i] - d[i] * (c[i + 1] + 2.0 * c[i]);
        d[i] = (c[i + 1] - c[i]) / d[i];
        c[i] *= 3.0;
    }
    c[nm1] *= 3.0;
    d[nm1] = d[nm2];
    (b, c, d)
}

// ---------------------------------------------------------------------------------------------
// PiecewiseLinear / PiecewiseConstant
// ---------------------------------------------------------------------------------------------

/// OpenSim's `PiecewiseLinearFunction`; extrapolates with the first/last segment's slope.
/// At an interior knot the slope is that of whichever segment OpenSim's bisection lands in.
#[derive(Debug, Clone, PartialEq)]
pub struct PiecewiseLinear {
    x: Vec<f64>,
    y: Vec<f64>,
    b: Vec<f64>,
}

impl PiecewiseLinear {
    pub fn new(x: Vec<f64>, y: Vec<f64>) -> Result<PiecewiseLinear, ModelError> {
        check_xy("PiecewiseLinearFunction", &x, &y, 2)?;
        let n = x.len();
        let mut b = vec![0.0; n];
        for i in 0..n - 1 {
            let range = TINY_NUMBER.max(x[i + 1] - x[i]);
            b[i] = (y[i + 1] - y[i]) / range;
        }
        b[n - 1] = b[n - 2];
        Ok(PiecewiseLinear { x, y, b })
    }

    pub fn x(&self) -> &[f64] {
        &self.x
    }

    pub fn y(&self) -> &[f64] {
        &self.y
    }

    fn derivs(&self, a: f64) -> [f64; 3] {
        let (x, y, b) = (&self.x, &self.y, &self.b);
        let n = x.len();
        if a.is_nan() {
            return [f64::NAN; 3];
        }
        if a < x[0] {
            return [y[0] + (a - x[0]) * b[0], b[0], 0.0];
        } else if a > x[n - 1] {
            return [y[n - 1] + (a - x[n - 1]) * b[n - 1], b[n - 1], 0.0];
        }
        if equal_within_error(a, x[0]) {
            return [y[0], b[0], 0.0];
        } else if equal_within_error(a, x[n - 1]) {
            return [y[n - 1], b[n - 1], 0.0];
        }
        let k = osim_interval(x, a);
        [y[k] + (a - x[k]) * b[k], b[k], 0.0]
    }
}

/// OpenSim's `PiecewiseConstantFunction`: `y[k]` on `x[k] < x < x[k+1]`, `y[0]` at and before
/// `x[0]`, `y[n-1]` at and after `x[n-1]`; at an interior knot the value of whichever interval
/// OpenSim's bisection lands in. All derivatives are 0.
#[derive(Debug, Clone, PartialEq)]
pub struct PiecewiseConstant {
    x: Vec<f64>,
    y: Vec<f64>,
}

impl PiecewiseConstant {
    pub fn new(x: Vec<f64>, y: Vec<f64>) -> Result<PiecewiseConstant, ModelError> {
        check_xy("PiecewiseConstantFunction", &x, &y, 2)?;
        Ok(PiecewiseConstant { x, y })
    }

    pub fn x(&self) -> &[f64] {
        &self.x
    }

    pub fn y(&self) -> &[f64] {
        &self.y
    }

    fn value(&self, a: f64) -> f64 {
        let (x, y) = (&self.x, &self.y);
        let n = x.len();
        if a.is_nan() {
            return f64::NAN;
        }
        if a < x[0] || equal_within_error(a, x[0]) {
            return y[0];
        }
        if a > x[n - 1] || equal_within_error(a, x[n - 1]) {
            return y[n - 1];
        }
        y[osim_interval(x, a)]
    }
}

// ---------------------------------------------------------------------------------------------
// StepFunction (SimTK::Function::Step)
// ---------------------------------------------------------------------------------------------

/// `StepFunction` as `SimTK::Function::Step(start_value, end_value, start_time, end_time)`.
#[derive(Debug, Clone, PartialEq)]
pub struct Step {
    y0: f64,
    y1: f64,
    yr: f64,
    zero: f64,
    x0: f64,
    x1: f64,
    ooxr: f64,
    sign: f64,
}

impl Step {
    pub fn new(
        start_time: f64,
        end_time: f64,
        start_value: f64,
        end_value: f64,
    ) -> Result<Step, ModelError> {
        if [start_time, end_time, start_value, end_value]
            .iter()
            .any(|v| !v.is_finite())
        {
            return Err(invalid("StepFunction: times and values must be finite"));
        }
        if start_time == end_time {
            return Err(invalid(format!(
                "StepFunction: a zero-length transition is illegal; both transition_start_time and \
                 transition_end_time are {start_time}"
            )));
        }
        let ooxr = 1.0 / (end_time - start_time);
        let sign = if ooxr > 0.0 {
            1.0
        } else if ooxr < 0.0 {
            -1.0
        } else {
            0.0
        };
        Ok(Step {
            y0: start_value,
            y1: end_value,
            yr: end_value - start_value,
            zero: 0.0 * start_value,
            x0: start_time,
            x1: end_time,
            ooxr,
            sign,
        })
    }

    fn derivs(&self, x: f64) -> [f64; 3] {
        if (x - self.x0) * self.sign <= 0.0 {
            return [self.y0, self.zero, self.zero];
        }
        if (x - self.x1) * self.sign >= 0.0 {
            return [self.y1, self.zero, self.zero];
        }
        // SimTK::stepAny and its derivatives with clampInPlace(0, xadj, 1).
        let t = ((x - self.x0) * self.ooxr).clamp(0.0, 1.0);
        let step_up = t * t * t * (10.0 + t * (6.0 * t - 15.0));
        let f = 0.0 + 1.0 * step_up;
        let xxm1 = t * (t - 1.0);
        let dstep_up = 30.0 * xxm1 * xxm1;
        let d2step_up = 60.0 * t * (1.0 + t * (2.0 * t - 3.0));
        [
            self.y0 + f * self.yr,
            1.0 * self.ooxr * dstep_up * self.yr,
            1.0 * (self.ooxr * self.ooxr) * d2step_up * self.yr,
        ]
    }
}

// ---------------------------------------------------------------------------------------------
// GCVSpline (SimTK::SplineFitter + Woltring's GCVSPL as translated in Simbody's gcvspl.cpp)
// ---------------------------------------------------------------------------------------------

/// OpenSim's `GCVSpline`: a natural smoothing spline of degree `2*half_order - 1` fitted by
/// Simbody's `SplineFitter` with unit weights: `fitFromErrorVariance(error_variance)` when
/// `error_variance >= 0` (OpenSim's default 0 gives an interpolating spline), `fitFromGCV`
/// when it is negative. OpenSim's `<weights>` and `<coefficients>` are not used.
#[derive(Debug, Clone, PartialEq)]
pub struct GcvSpline {
    half_order: usize,
    error_variance: f64,
    x: Vec<f64>,
    y: Vec<f64>,
    coefficients: Vec<f64>,
}

impl GcvSpline {
    /// Fits the spline (at least `2*half_order` points, x strictly increasing).
    pub fn new(
        half_order: usize,
        error_variance: f64,
        x: Vec<f64>,
        y: Vec<f64>,
    ) -> Result<GcvSpline, ModelError> {
        let mut fitted = Self::fit_columns(half_order, error_variance, &x, &[&y]);
        fitted.pop().expect("one column")
    }

    /// One spline per column of `ys` on the same knots `x`, each bit for bit what
    /// [`GcvSpline::new`] fits alone; the work that depends on the knots only, and the first
    /// phase of the smoothing-parameter search, are shared (see `gcvspl::fit_columns`).
    pub fn fit_columns(
        half_order: usize,
        error_variance: f64,
        x: &[f64],
        ys: &[&[f64]],
    ) -> Vec<Result<GcvSpline, ModelError>> {
        let (md, val) = if error_variance < 0.0 {
            (2, 0.0)
        } else {
            (3, error_variance)
        };
        Self::fit_each(half_order, error_variance, x, ys, |cols| {
            gcvspl::fit_columns(half_order, x, cols, md, val)
        })
    }

    /// `SimTK::SplineFitter::fitForSmoothingParameter(2*half_order - 1, x, y, p)`: the spline
    /// at the fixed smoothing parameter `p` (GCVSPL mode 1, no search; `p = 0` interpolates).
    /// OpenSim's muscle curves (`SmoothSegmentedFunction`) invert their Bézier segments from
    /// such splines' first guesses, so the guesses, and the Newton steps after them, are
    /// OpenSim's bit for bit.
    pub fn with_smoothing_parameter(
        half_order: usize,
        p: f64,
        x: Vec<f64>,
        y: Vec<f64>,
    ) -> Result<GcvSpline, ModelError> {
        if !p.is_finite() || p < 0.0 {
            return Err(invalid(
                "GCVSpline: the smoothing parameter must be finite and >= 0",
            ));
        }
        let mut fitted = Self::fit_each(half_order, 0.0, &x, &[&y], |cols| {
            gcvspl::fit_columns(half_order, &x, cols, 1, p)
        });
        fitted.pop().expect("one column")
    }

    /// The spline's value at `t` (its natural polynomial continuation outside the knots).
    pub fn value_at(&self, t: f64) -> f64 {
        self.deriv(0, t)
    }

    /// The interpolating splines (error variance 0) of the columns `ys` on the knots `x`,
    /// without the smoothing-parameter search: each at the smallest parameter the search can
    /// reach. With error variance 0 the search minimises the residual, which falls with the
    /// parameter until it reaches rounding noise; it stops somewhere in that noise, 1e-15 to
    /// ~1e-12 in `p·el` on ground-reaction data, where every spline interpolates the data to
    /// rounding. So these splines differ from [`GcvSpline::fit_columns`]' (OpenSim's) by
    /// rounding only (tests/external_loads_window.rs measures it on a real file), for one
    /// band decomposition instead of ~80 per column.
    pub fn interpolating_columns(
        half_order: usize,
        x: &[f64],
        ys: &[&[f64]],
    ) -> Vec<Result<GcvSpline, ModelError>> {
        Self::fit_each(half_order, 0.0, x, ys, |cols| {
            gcvspl::interpolating_columns(half_order, x, cols)
                .into_iter()
                .map(Some)
                .collect()
        })
    }

    /// The splines of the columns `ys`: each column checked, the valid non-zero ones fitted
    /// by `fit` (None: its search did not converge), the all-zero ones given zero
    /// coefficients. All-zero data (the swing foot's GRF columns) fit to all-zero
    /// coefficients whatever the smoothing parameter: every operation of the band solve acts
    /// on zeros. The search is skipped: bit-identical where it ends, and the exact answer
    /// where it would not (on long all-zero columns it exhausts its step limit; see the tests).
    fn fit_each(
        half_order: usize,
        error_variance: f64,
        x: &[f64],
        ys: &[&[f64]],
        fit: impl FnOnce(&[&[f64]]) -> Vec<Option<Vec<f64>>>,
    ) -> Vec<Result<GcvSpline, ModelError>> {
        let checked: Vec<Result<(), ModelError>> = ys
            .iter()
            .map(|y| Self::check(half_order, error_variance, x, y))
            .collect();
        let searched: Vec<usize> = (0..ys.len())
            .filter(|&j| checked[j].is_ok() && ys[j].iter().any(|&v| v != 0.0))
            .collect();
        let mut fitted = if searched.is_empty() {
            Vec::new()
        } else {
            let cols: Vec<&[f64]> = searched.iter().map(|&j| ys[j]).collect();
            fit(&cols)
        }
        .into_iter();
        let mut next_searched = searched.iter().peekable();
        checked
            .into_iter()
            .enumerate()
            .map(|(j, ok)| {
                ok?;
                let coefficients = if next_searched.next_if_eq(&&j).is_some() {
                    fitted.next().flatten().ok_or_else(|| {
                        invalid("GCVSpline: the smoothing-parameter search did not converge")
                    })?
                } else {
                    vec![0.0; x.len()]
                };
                Ok(GcvSpline {
                    half_order,
                    error_variance,
                    x: x.to_vec(),
                    y: ys[j].to_vec(),
                    coefficients,
                })
            })
            .collect()
    }

    /// What a fit needs of its inputs: a supported half-order, a finite error variance and at
    /// least `2*half_order` finite points with x strictly increasing.
    fn check(
        half_order: usize,
        error_variance: f64,
        x: &[f64],
        y: &[f64],
    ) -> Result<(), ModelError> {
        if half_order < 1 {
            return Err(invalid(
                "GCVSpline: half_order must be at least 1 (degree = 2*half_order - 1)",
            ));
        }
        if half_order > MAX_GCV_HALF_ORDER {
            return Err(ModelError::new(
                ModelErrorKind::Unsupported,
                format!("GCVSpline: half_order {half_order} is above the supported maximum {MAX_GCV_HALF_ORDER}"),
            ));
        }
        if !error_variance.is_finite() {
            return Err(invalid("GCVSpline: error_variance must be finite"));
        }
        let min = 2 * half_order;
        if x.len() == y.len() && x.len() < min {
            return Err(invalid(format!(
                "GCVSpline with half_order {half_order} needs at least {min} points (2*half_order), found {}",
                x.len()
            )));
        }
        check_xy("GCVSpline", x, y, min)
    }

    pub fn half_order(&self) -> usize {
        self.half_order
    }

    pub fn degree(&self) -> usize {
        2 * self.half_order - 1
    }

    pub fn error_variance(&self) -> f64 {
        self.error_variance
    }

    pub fn x(&self) -> &[f64] {
        &self.x
    }

    pub fn y(&self) -> &[f64] {
        &self.y
    }

    /// The spline's coefficients (what OpenSim writes back into `<coefficients>`).
    pub fn coefficients(&self) -> &[f64] {
        &self.coefficients
    }

    fn deriv(&self, order: usize, t: f64) -> f64 {
        if t.is_nan() {
            return f64::NAN;
        }
        gcvspl::splder(order, self.half_order, t, &self.x, &self.coefficients)
    }
}

/// A faithful port of the routines of Simbody's `gcvspl.cpp` (f2c translation of Woltring's
/// GCVSPL.FOR, 1985/86) used by `SplineFitter` and `Spline`, for one data column with unit
/// weights. BASIS, PREP, SPLDER and the search in `fit` keep the Fortran's 1-based indices;
/// SPLC and its band routines use 0-based offsets (see the note before `interior`). Either way
/// every floating-point operation and its order are the Fortran's, so the results are
/// bit-identical to OpenSim's.
mod gcvspl {
    /// Band matrix `A(lo..=hi, 1..=n)` stored column by column, as in the Fortran.
    struct Band {
        lo: isize,
        rows: isize,
        v: Vec<f64>,
    }

    impl Band {
        fn new(lo: isize, hi: isize, n: usize) -> Band {
            let rows = hi - lo + 1;
            Band {
                lo,
                rows,
                v: vec![0.0; rows as usize * n],
            }
        }
        #[inline]
        fn idx(&self, l: isize, i: isize) -> usize {
            debug_assert!(l >= self.lo && l < self.lo + self.rows && i >= 1);
            ((l - self.lo) + (i - 1) * self.rows) as usize
        }
        #[inline]
        fn get(&self, l: isize, i: isize) -> f64 {
            self.v[self.idx(l, i)]
        }
        #[inline]
        fn set(&mut self, l: isize, i: isize, val: f64) {
            let k = self.idx(l, i);
            self.v[k] = val;
        }
    }

    #[inline]
    fn at(x: &[f64], i: isize) -> f64 {
        x[(i - 1) as usize]
    }

    /// BASIS: B-spline basis values at the knots (`b(1-m..m-1, n)`); returns their mean |.|.
    fn basis(m: isize, n: isize, x: &[f64], b: &mut Band) -> f64 {
        if m == 1 {
            for i in 1..=n {
                b.set(0, i, 1.0);
            }
            return 1.0;
        }
        // q(1-m..m)
        let mut q = vec![0.0; 2 * m as usize];
        let qi = |j: isize| (j + m - 1) as usize;
        let mm1 = m - 1;
        let mp1 = m + 1;
        let m2 = 2 * m;
        for l in 1..=n {
            for j in -mm1..=m {
                q[qi(j)] = 0.0;
            }
            q[qi(mm1)] = 1.0;
            if l != 1 && l != n {
                q[qi(mm1)] = 1.0 / (at(x, l + 1) - at(x, l - 1));
            }
            let arg = at(x, l);
            for i in 3..=m2 {
                let mut ir = mp1 - i;
                let mut v = q[qi(ir)];
                if l < i {
                    for j in (l + 1)..=i {
                        let u = v;
                        v = q[qi(ir + 1)];
                        q[qi(ir)] = u + (at(x, j) - arg) * v;
                        ir += 1;
                    }
                }
                let j1 = (l - i + 1).max(1);
                let j2 = (l - 1).min(n - i);
                if j1 <= j2 {
                    if i < m2 {
                        for j in j1..=j2 {
                            let y = at(x, i + j);
                            let u = v;
                            v = q[qi(ir + 1)];
                            q[qi(ir)] = u + (v - u) * (y - arg) / (y - at(x, j));
                            ir += 1;
                        }
                    } else {
                        for j in j1..=j2 {
                            let u = v;
                            v = q[qi(ir + 1)];
                            q[qi(ir)] = (arg - at(x, j)) * u + (at(x, i + j) - arg) * v;
                            ir += 1;
                        }
                    }
                }
                let nmip1 = n - i + 1;
                if nmip1 < l {
                    for j in nmip1..=(l - 1) {
                        let u = v;
                        v = q[qi(ir + 1)];
                        q[qi(ir)] = (arg - at(x, j)) * u + v;
                        ir += 1;
                    }
                }
            }
            for j in -mm1..=mm1 {
                b.set(j, l, q[qi(j)]);
            }
        }
        for i in 1..=mm1 {
            for k in i..=mm1 {
                b.set(-k, i, 0.0);
                b.set(k, n + 1 - i, 0.0);
            }
        }
        let mut bl = 0.0;
        for i in 1..=n {
            for k in -mm1..=mm1 {
                bl += b.get(k, i).abs();
            }
        }
        bl / n as f64
    }

    /// PREP: the weighted divided-difference matrix `we(-m..m, n)`; returns its mean |.|.
    /// `we.v` is used as the Fortran's flat `WE(1..(2m+1)n)`.
    fn prep(m: isize, n: isize, x: &[f64], w: &[f64], we: &mut Band) -> f64 {
        let wv = &mut we.v;
        let set = |wv: &mut Vec<f64>, jj: isize, val: f64| wv[(jj - 1) as usize] = val;
        let m2 = 2 * m;
        let mp1 = m + 1;
        let m2m1 = m2 - 1;
        let m2p1 = m2 + 1;
        let nm = n - m;
        let mut f1: f64 = -1.0;
        if m != 1 {
            for i in 2..=m {
                f1 = -f1 * i as f64;
            }
            for i in mp1..=m2m1 {
                f1 *= i as f64;
            }
        }
        let mut i1 = 1;
        let mut i2 = m;
        let mut jm = mp1;
        for j in 1..=n {
            let mut inc = m2p1;
            let f;
            if j > nm {
                f1 = -f1;
                f = f1;
            } else if j < mp1 {
                inc = 1;
                f = f1;
            } else {
                f = f1 * (at(x, j + m) - at(x, j - m));
            }
            if j > mp1 {
                i1 += 1;
            }
            if i2 < n {
                i2 += 1;
            }
            let mut jj = jm;
            let mut ff = f;
            let mut y = at(x, i1);
            let i1p1 = i1 + 1;
            for i in i1p1..=i2 {
                ff /= y - at(x, i);
            }
            set(wv, jj, ff);
            jj += m2;
            let i2m1 = i2 - 1;
            if i1p1 <= i2m1 {
                for l in i1p1..=i2m1 {
                    ff = f;
                    y = at(x, l);
                    for i in i1..=(l - 1) {
                        ff /= y - at(x, i);
                    }
                    for i in (l + 1)..=i2 {
                        ff /= y - at(x, i);
                    }
                    set(wv, jj, ff);
                    jj += m2;
                }
            }
            ff = f;
            y = at(x, i2);
            for i in i1..=i2m1 {
                ff /= y - at(x, i);
            }
            set(wv, jj, ff);
            jm += inc;
        }
        let mut kl = 1;
        let n2m = m2p1 * n + 1;
        for i in 1..=m {
            let ku = kl + m - i;
            for k in kl..=ku {
                set(wv, k, 0.0);
                set(wv, n2m - k, 0.0);
            }
            kl += m2p1;
        }
        let mut jj = 0;
        let mut el = 0.0;
        for i in 1..=n {
            let wi = at(w, i);
            for _ in 1..=m2p1 {
                jj += 1;
                let k = (jj - 1) as usize;
                wv[k] /= wi;
                el += wv[k].abs();
            }
        }
        el / n as f64
    }

    // SPLC and the routines it calls (BANDET, BANSOL, TRINV) run once per trial smoothing
    // parameter (~70 times per fit) and dominate the cost of a fit. They are written here as
    // steps on one column (or row) of the bands, working on the flat column-major storage with
    // 0-based column numbers and unsigned offsets, but each step performs exactly the
    // Fortran's floating-point operations in the Fortran's order, on the same values, so the
    // results are bit-identical. `Work::splc` interleaves steps of routines that do not depend
    // on each other (see there).
    //
    // Layout: in a band of half-width `m` (`e(-m..m, n)`, `2m + 1` rows) the centre of column
    // `i` (0-based) is `ci = i*(2m + 1) + m` and, with `s = 2m`,
    //   e(l, i)     is at `ci + l`        (l may be negative),
    //   e(l, i + k) is at `ci + s*k + (l + k)`, so the anti-diagonal e(-k, i + k) is at
    //                `ci + s*k` and e(k, i - k) at `ci - s*k`.
    // Each step takes a sub-slice of the band around `ci`, so that when `m` is a compile-time
    // constant (see `Work::splc`) all its offsets are constants and its loops unroll.
    //
    // The loops over columns are split into the edges, where a band is cut off by the first or
    // the last column (the Fortran's `min(m, i-1)` / `min(m, n-i)`), and the interior, where
    // that bound is `m` itself.

    /// The interior `a..b` of `0..n` for a band of half-width `m`, where `min(m, i)` and
    /// `min(m, n-1-i)` are both `m` (`a <= b`; empty when `n < 2m + 1`).
    #[inline(always)]
    fn interior(m: usize, n: usize) -> (usize, usize) {
        let a = m.min(n);
        (a, n.saturating_sub(m).max(a))
    }

    /// SPLC's `e = b + dp*we`, column `j` (`b` has no rows -m and m). The Fortran fills only
    /// the entries inside the matrix; the ones cut off in the first and last `m` columns are
    /// never read, so whole columns are filled here.
    #[inline(always)]
    fn fill_col(e: &mut [f64], b: &[f64], we: &[f64], m: usize, j: usize, dp: f64) {
        let r = 2 * m + 1;
        let ej = &mut e[j * r..(j + 1) * r];
        let wj = &we[j * r..(j + 1) * r];
        let bj = &b[j * (r - 2)..(j + 1) * (r - 2)];
        ej[0] = dp * wj[0];
        for l in 1..r - 1 {
            ej[l] = bj[l - 1] + dp * wj[l];
        }
        ej[r - 1] = dp * wj[r - 1];
    }

    /// BANDET (LU decomposition of the band matrix `e(-m..m, n)` in place), the step for
    /// column `i` (Fortran `i + 1`), with `mi = min(m, i)` and `lm = min(m, n-1-i)`. It
    /// finalises `e(0..m, i)` (U) and `e(-l, i+l)` (L).
    ///
    /// `l1` is `e(-1, i)` (when `mi >= 1`), which the step for column `i-1` computed and
    /// returned; the step returns `e(-1, i+1)` (when `lm >= 1`). The value is used from a
    /// register rather than read back from `e`: the chain of divisions by the pivots runs
    /// through it, and reading it back would add a store-to-load delay to every step.
    #[inline(always)]
    fn bandet_col(e: &mut [f64], m: usize, i: usize, mi: usize, lm: usize, l1: f64) -> f64 {
        let s = 2 * m;
        let ci = i * (s + 1) + m;
        // e(k, i-k) for k <= mi up to e(-l, i+l) for l <= lm.
        let w = &mut e[ci - s * mi..ci + s * lm + 1];
        let c = s * mi; // e(0, i)
        debug_assert!(mi == 0 || w[c - 1].to_bits() == l1.to_bits());
        // (The loops over k below take their k = 1 term, the one with e(-1, i) = l1, first.)
        let mut di = w[c];
        if mi >= 1 {
            di -= l1 * w[c - s];
            for k in 2..mi + 1 {
                di -= w[c - k] * w[c - s * k]; // e(-k, i) * e(k, i-k)
            }
            w[c] = di;
        }
        let mut l1_next = 0.0;
        for l in 1..lm + 1 {
            let mut dl = w[c + s * l]; // e(-l, i+l)
            let km = (m - l).min(mi); // min(m-l, i)
            if km >= 1 {
                let mut du = w[c + l]; // e(l, i)
                du -= l1 * w[c + l - s];
                dl -= w[c + s * l - 1] * w[c - s];
                for k in 2..km + 1 {
                    du -= w[c - k] * w[c + l - s * k]; // e(-k, i) * e(l+k, i-k)
                    dl -= w[c + s * l - k] * w[c - s * k]; // e(-l-k, l+i) * e(k, i-k)
                }
                w[c + l] = du;
            }
            let v = dl / di;
            w[c + s * l] = v;
            if l == 1 {
                l1_next = v;
            }
        }
        l1_next
    }

    /// BANSOL (solution with the decomposed band matrix, one right-hand side), forward step
    /// for row `i`, `mi = min(m, i)`: `c(i) = y(i) - sum_l e(-l,i) c(i-l)`. (The Fortran's
    /// `c(1) = y(1)` is this step with `mi = 0`.) `c1` is `c(i-1)`, the previous step's
    /// result, used from a register as in `bandet_col`; returns `c(i)`.
    #[inline(always)]
    fn bansol_fwd(
        e: &[f64],
        y: &[f64],
        c: &mut [f64],
        m: usize,
        i: usize,
        mi: usize,
        c1: f64,
    ) -> f64 {
        let ci = i * (2 * m + 1) + m;
        let ew = &e[ci - mi..ci + 1];
        let cw = &mut c[i - mi..i + 1];
        debug_assert!(mi == 0 || cw[mi - 1].to_bits() == c1.to_bits());
        let mut d = y[i];
        if mi >= 1 {
            d -= ew[mi - 1] * c1;
        }
        for l in 2..mi + 1 {
            d -= ew[mi - l] * cw[mi - l];
        }
        cw[mi] = d;
        d
    }

    /// BANSOL, backward step for row `i`, `mi = min(m, n-1-i)`:
    /// `c(i) = (c(i) - sum_l e(l,i) c(i+l)) / e(0,i)`. (The Fortran's `c(n) = c(n) / e(0,n)`
    /// is this step with `mi = 0`.) `c1` is `c(i+1)`, the previous step's result, used from a
    /// register as in `bandet_col`; returns `c(i)`.
    #[inline(always)]
    fn bansol_bwd(e: &[f64], c: &mut [f64], m: usize, i: usize, mi: usize, c1: f64) -> f64 {
        let ci = i * (2 * m + 1) + m;
        let ew = &e[ci..ci + mi + 1];
        let cw = &mut c[i..i + mi + 1];
        debug_assert!(mi == 0 || cw[1].to_bits() == c1.to_bits());
        let mut d = cw[0];
        if mi >= 1 {
            d -= ew[1] * c1;
        }
        for l in 2..mi + 1 {
            d -= ew[l] * cw[l];
        }
        let v = d / ew[0];
        cw[0] = v;
        v
    }

    /// TRINV (central bands of the inverse of the decomposed `e`, overwriting `e`), the step
    /// for column `i < n-1`, `mi = min(m, n-1-i)`; the Fortran's first step, for column `n-1`,
    /// is `e(0, n-1) = 1 / e(0, n-1)`. `un[k]` and `ln[k]` are the Fortran's scratch `e(k, n)`
    /// and `e(-k, 1)`: entries outside the band, which nothing else reads (the Fortran zeroes
    /// them at the end).
    ///
    /// `d1` is the new `e(0, i+1)`, which the previous step computed and returned; the step
    /// returns the new `e(0, i)`. As in `bandet_col`, the value is used from a register.
    #[inline(always)]
    fn trinv_col(
        e: &mut [f64],
        un: &mut [f64],
        ln: &mut [f64],
        m: usize,
        i: usize,
        mi: usize,
        d1: f64,
    ) -> f64 {
        let s = 2 * m;
        let ci = i * (s + 1) + m;
        // e(0, i) up to e(0, i+mi).
        let w = &mut e[ci..ci + (s + 1) * mi + 1];
        let un = &mut un[..mi + 1];
        let ln = &mut ln[..mi + 1];
        debug_assert!(w[s + 1].to_bits() == d1.to_bits());
        let mut dd = 1.0 / w[0];
        for k in 1..mi + 1 {
            un[k] = w[k] * dd; // e(k, n) = e(k, i) * dd
            ln[k] = w[s * k]; // e(-k, 1) = e(-k, k+i)
        }
        dd += dd;
        for j in (1..mi + 1).rev() {
            // The k = 1 terms first: e(j-1, i+1) and e(1-j, i+j) are e(0, i+1) = d1 for j = 1.
            let (up1, lo1) = if j == 1 {
                (d1, d1)
            } else {
                (w[s + j], w[s * j + 1])
            };
            let mut du = 0.0;
            let mut dl = 0.0;
            du -= un[1] * up1;
            dl -= ln[1] * lo1;
            for k in 2..mi + 1 {
                du -= un[k] * w[s * k + j]; // e(k, n) * e(j-k, i+k)
                dl -= ln[k] * w[s * j + k]; // e(-k, 1) * e(k-j, i+j)
            }
            w[j] = du; // e(j, i)
            w[s * j] = dl; // e(-j, j+i)
            dd -= un[j] * dl + ln[j] * du;
        }
        let v = dd / 2.0;
        w[0] = v;
        v
    }

    /// TRINV's trace of `b * e^-1`, the terms of column `i`: `sum_k b(k,i) * e(-k,k+i)` over
    /// `k = -mn..=mp` (`mn = min(m, i)`, `mp = min(m, n-1-i)`), added to `dd` one by one.
    #[inline(always)]
    fn trace_col(b: &[f64], e: &[f64], m: usize, i: usize, mn: usize, mp: usize, dd: &mut f64) {
        let s = 2 * m;
        let ci = i * (s + 1) + m;
        let bw = &b[ci - mn..ci + mp + 1];
        let ew = &e[ci - s * mn..ci + s * mp + 1];
        for t in 0..mn + mp + 1 {
            *dd += bw[t] * ew[s * t];
        }
    }

    /// SPLC's residual for row `i`: `-y(i) + sum_l b(l,i) c(i+l)` over `l = -mn..=mp`
    /// (`mn = min(m-1, i)`, `mp = min(m-1, n-1-i)`), `b` being `(1-m..m-1, n)`.
    #[inline(always)]
    fn resid(b: &[f64], c: &[f64], y: &[f64], m: usize, i: usize, mn: usize, mp: usize) -> f64 {
        let cb = i * (2 * m - 1) + (m - 1);
        let bw = &b[cb - mn..cb + mp + 1];
        let cw = &c[i - mn..i + mp + 1];
        let mut dt = -y[i];
        for t in 0..mn + mp + 1 {
            dt += bw[t] * cw[t];
        }
        dt
    }

    /// What every column fitted on the same knots shares: BASIS's `b`, PREP's `we` and the
    /// ratio `el` of their mean magnitudes (unit weights).
    struct Knots {
        m: usize,
        n: usize,
        wx: Vec<f64>,
        wy: f64,
        el: f64,
        b: Band,
        we: Band,
    }

    impl Knots {
        fn new(half_order: usize, x: &[f64]) -> Knots {
            let (m, n) = (half_order as isize, x.len() as isize);
            let nu = x.len();
            let wx = vec![1.0; nu];
            let mut b = Band::new(1 - m, m - 1, nu);
            let mut we = Band::new(-m, m, nu);
            let bl = basis(m, n, x, &mut b);
            let el = prep(m, n, x, &wx, &mut we);
            Knots {
                m: half_order,
                n: nu,
                wx,
                wy: 1.0,
                el: el / bl,
                b,
                we,
            }
        }

        /// SPLC's scaled smoothing parameter `dp` for `p`, kept within 1e-15 and 1e15 of
        /// `1/el`, and the `p` it reports (`stat[4]`: 0 or the upper bound when clamped).
        #[inline(always)]
        fn smoothing(&self, p: f64) -> (f64, f64) {
            const EPS: f64 = 1e-15;
            let el = self.el;
            let (mut dp, mut stat4) = (p, p);
            let pel = p * el;
            if pel < EPS {
                dp = EPS / el;
                stat4 = 0.0;
            }
            if pel * EPS > 1.0 {
                dp = 1.0 / (el * EPS);
                stat4 = dp;
            }
            (dp, stat4)
        }
    }

    /// The end of SPLC: its statistics from the trace `dd` of `b * e^-1`, the scaled
    /// parameter `dp` and the residual sum `esn`; returns the criterion of mode `md`.
    #[inline(always)]
    fn criterion(
        stat: &mut [f64; 7],
        md: i32,
        val: f64,
        n: usize,
        dd: f64,
        dp: f64,
        esn: f64,
    ) -> f64 {
        stat[3] = dd * dp;
        let trn = stat[3] / n as f64;
        let esn = esn / n as f64; // n * k with k = 1 column
        stat[6] = esn / trn;
        stat[1] = stat[6] / trn;
        stat[2] = esn;
        if md.abs() != 3 {
            stat[5] = stat[6] - esn;
            match md.abs() {
                1 => 0.0,
                2 => stat[1],
                _ => (stat[3] - val).abs(),
            }
        } else {
            stat[5] = esn - val * (trn * 2.0 - 1.0);
            stat[5]
        }
    }

    /// SPLC's `e = b + dp*we`, filled column by column, and BANDET on it. BANDET's step for
    /// column `i` reads and writes the columns up to `i+m`, so column `i+m` is filled just
    /// before it; after the step, `after(e, i, min(m, i))` runs (BANSOL's forward step for
    /// row `i` reads row `i` of L, final by then). `l1` = e(-1, i) passes from step to step in
    /// a register (see `bandet_col`).
    #[inline(always)]
    fn fill_and_bandet(
        e: &mut [f64],
        b: &[f64],
        we: &[f64],
        m: usize,
        n: usize,
        dp: f64,
        mut after: impl FnMut(&mut [f64], usize, usize),
    ) {
        let (ia, ib) = interior(m, n);
        let mut l1 = 0.0;
        for j in 0..m.min(n) {
            fill_col(e, b, we, m, j, dp);
        }
        for i in 0..ia {
            if i + m < n {
                fill_col(e, b, we, m, i + m, dp);
            }
            l1 = bandet_col(e, m, i, i, m.min(n - 1 - i), l1);
            after(e, i, i);
        }
        for i in ia..ib {
            fill_col(e, b, we, m, i + m, dp);
            l1 = bandet_col(e, m, i, m, m, l1);
            after(e, i, m);
        }
        for i in ib..n {
            l1 = bandet_col(e, m, i, m.min(i), n - 1 - i, l1);
            after(e, i, m.min(i));
        }
    }

    /// TRINV's backward sweep over the decomposed `e`, with `before(e, i, min(m, n-1-i))`
    /// run before its step for column `i` (BANSOL's backward step for row `i` reads U's
    /// column `i`, which that step overwrites). `d1` = e(0, i+1) passes from step to step
    /// in a register.
    #[inline(always)]
    fn trinv_sweep(
        e: &mut [f64],
        m: usize,
        n: usize,
        mut before: impl FnMut(&[f64], usize, usize),
    ) {
        let mut un = [0.0; super::MAX_GCV_HALF_ORDER + 1];
        let mut ln = [0.0; super::MAX_GCV_HALF_ORDER + 1];
        before(e, n - 1, 0);
        let cn = (n - 1) * (2 * m + 1) + m;
        let mut d1 = 1.0 / e[cn];
        e[cn] = d1;
        let nm = n.saturating_sub(m);
        for i in (nm..n - 1).rev() {
            before(e, i, n - 1 - i);
            d1 = trinv_col(e, &mut un, &mut ln, m, i, n - 1 - i, d1);
        }
        for i in (0..nm).rev() {
            before(e, i, m);
            d1 = trinv_col(e, &mut un, &mut ln, m, i, m, d1);
        }
    }

    /// SPLC for one column.
    struct Work<'a> {
        k: &'a Knots,
        y: &'a [f64],
        md: i32,
        val: f64,
        bwe: Band,
        c: Vec<f64>,
        /// stat[1..=6] of the Fortran (index 0 unused).
        stat: [f64; 7],
    }

    impl<'a> Work<'a> {
        fn new(k: &'a Knots, y: &'a [f64], md: i32, val: f64) -> Work<'a> {
            let m = k.m as isize;
            Work {
                k,
                y,
                md,
                val,
                bwe: Band::new(-m, m, k.n),
                c: vec![0.0; k.n],
                stat: [0.0; 7],
            }
        }

        /// SPLC: fits for smoothing parameter `p`; returns the criterion of mode `md`.
        fn splc(&mut self, p: f64) -> f64 {
            // The same code, compiled with `m` a constant for the usual half-orders (2 for
            // cubic splines) so that the band loops unroll.
            match self.k.m {
                1 => self.splc_m(1, p),
                2 => self.splc_m(2, p),
                3 => self.splc_m(3, p),
                m => self.splc_m(m, p),
            }
        }

        /// SPLC for half-order `m` (== `self.k.m`).
        ///
        /// The Fortran fills `e = b + dp*we`, then runs BANDET, BANSOL (forward, then
        /// backward), TRINV (a backward sweep, then the trace) and the residual sum one after
        /// another. Each of them is one long chain of dependent floating-point operations
        /// (with divisions in BANDET and BANSOL), so here they are interleaved where one does
        /// not need the other's results; every value is still computed by the same
        /// operations, in the same order, from the same inputs:
        /// - column `j` of `e` is filled just before BANDET's step for column `j-m`, the
        ///   first to touch it;
        /// - BANSOL's forward step for row `i` reads `e(-l, i)` (`l = 1..m`, row `i` of L),
        ///   final once BANDET has done column `i-1`;
        /// - BANSOL's backward step for row `i` reads U's column `i`, which TRINV's step for
        ///   column `i` overwrites, so it goes first; neither uses the other's results;
        /// - the trace and the residual sum are independent sums over the columns in order.
        ///
        /// The value on which each step's chain waits for the previous step is passed from
        /// step to step in a register (`l1`, `c1`, `d1`; see `bandet_col`).
        #[inline(always)]
        fn splc_m(&mut self, m: usize, p: f64) -> f64 {
            let k = self.k;
            let n = k.n;
            let (dp, stat4) = k.smoothing(p);
            self.stat[4] = stat4;
            let (b, we, y) = (&k.b.v[..], &k.we.v[..], self.y);
            let (e, c) = (&mut self.bwe.v[..], &mut self.c[..]);

            // BANDET, with BANSOL's forward steps (`c1` = c(i-1)).
            let mut c1 = 0.0;
            fill_and_bandet(e, b, we, m, n, dp, |e, i, mi| {
                c1 = bansol_fwd(e, y, c, m, i, mi, c1);
            });

            // BANSOL's backward steps, with TRINV's backward sweep (`c1` = c(i+1)).
            let mut c1 = 0.0;
            trinv_sweep(e, m, n, |e, i, mi| {
                c1 = bansol_bwd(e, c, m, i, mi, c1);
            });

            // TRINV's trace, with the residual sum.
            let (ia, ib) = interior(m, n);
            let (wx, wy) = (&k.wx[..], k.wy);
            let mut dd = 0.0;
            let mut esn = 0.0;
            let m1 = m - 1;
            for i in 0..ia {
                trace_col(we, e, m, i, i, m.min(n - 1 - i), &mut dd);
                let dt = resid(b, c, y, m, i, m1.min(i), m1.min(n - 1 - i));
                esn += dt * dt * wx[i] * wy;
            }
            for i in ia..ib {
                trace_col(we, e, m, i, m, m, &mut dd);
                let dt = resid(b, c, y, m, i, m1, m1);
                esn += dt * dt * wx[i] * wy;
            }
            for i in ib..n {
                trace_col(we, e, m, i, m.min(i), n - 1 - i, &mut dd);
                let dt = resid(b, c, y, m, i, m1.min(i), m1.min(n - 1 - i));
                esn += dt * dt * wx[i] * wy;
            }
            criterion(&mut self.stat, self.md, self.val, n, dd, dp, esn)
        }
    }

    /// SPLC for many columns on the same knots at the same smoothing parameter: the band
    /// matrix `e = b + dp*we`, its decomposition (BANDET) and the trace of its inverse
    /// (TRINV) depend on the knots and `dp` only, so they are computed once for all columns;
    /// each column has its own solution (BANSOL) and residual sum. The columns are
    /// interleaved (`c[i*lanes + k]` is row `i` of column `k`), so that each step of the
    /// solution's dependency chain (a division by a pivot per row) runs for every column at
    /// once. Every value is computed by SPLC's operations in SPLC's order.
    struct Batch {
        lanes: usize,
        /// The columns' data, interleaved.
        y: Vec<f64>,
        /// Their solutions at the last smoothing parameter, interleaved.
        c: Vec<f64>,
        /// Their residual sums (not yet divided by `n`).
        esn: Vec<f64>,
        e: Band,
    }

    impl Batch {
        fn new(k: &Knots, ys: &[&[f64]]) -> Batch {
            let lanes = ys.len();
            let mut y = vec![0.0; k.n * lanes];
            for (j, col) in ys.iter().enumerate() {
                for (i, v) in col.iter().enumerate() {
                    y[i * lanes + j] = *v;
                }
            }
            let m = k.m as isize;
            Batch {
                lanes,
                y,
                c: vec![0.0; k.n * lanes],
                esn: vec![0.0; lanes],
                e: Band::new(-m, m, k.n),
            }
        }

        /// Column `j`'s solution.
        fn column(&self, j: usize) -> Vec<f64> {
            self.c.iter().skip(j).step_by(self.lanes).copied().collect()
        }

        /// SPLC at `p` for every column: fills `c` and `esn`; returns `dp`, `stat[4]` and
        /// the trace `dd`.
        fn splc(&mut self, k: &Knots, p: f64) -> (f64, f64, f64) {
            match k.m {
                1 => self.splc_m(k, 1, p),
                2 => self.splc_m(k, 2, p),
                3 => self.splc_m(k, 3, p),
                m => self.splc_m(k, m, p),
            }
        }

        #[inline(always)]
        fn splc_m(&mut self, k: &Knots, m: usize, p: f64) -> (f64, f64, f64) {
            let n = k.n;
            let lanes = self.lanes;
            let (dp, stat4) = k.smoothing(p);
            let (b, we) = (&k.b.v[..], &k.we.v[..]);
            let e = &mut self.e.v[..];
            let r = 2 * m + 1;

            // Fill and BANDET, once for all columns.
            fill_and_bandet(e, b, we, m, n, dp, |_, _, _| {});

            // BANSOL forward (`bansol_fwd`): c(i) = y(i) - e(-1,i) c(i-1) - e(-2,i) c(i-2) ...
            let c = &mut self.c[..];
            for i in 0..n {
                let ci = i * r + m;
                let (done, rest) = c.split_at_mut(i * lanes);
                let row = &mut rest[..lanes];
                row.copy_from_slice(&self.y[i * lanes..(i + 1) * lanes]);
                for l in 1..m.min(i) + 1 {
                    let el = e[ci - l];
                    let prev = &done[(i - l) * lanes..(i - l + 1) * lanes];
                    for (d, cp) in row.iter_mut().zip(prev) {
                        *d -= el * *cp;
                    }
                }
            }
            // BANSOL backward (`bansol_bwd`): c(i) = (c(i) - e(1,i) c(i+1) - ...) / e(0,i).
            for i in (0..n).rev() {
                let ci = i * r + m;
                let (head, after) = c.split_at_mut((i + 1) * lanes);
                let row = &mut head[i * lanes..];
                for l in 1..m.min(n - 1 - i) + 1 {
                    let el = e[ci + l];
                    let next = &after[(l - 1) * lanes..l * lanes];
                    for (d, cn) in row.iter_mut().zip(next) {
                        *d -= el * *cn;
                    }
                }
                let pivot = e[ci];
                for d in row.iter_mut() {
                    *d /= pivot;
                }
            }

            // TRINV's backward sweep (after every column's solution: it overwrites U), then
            // its trace.
            trinv_sweep(e, m, n, |_, _, _| {});
            let mut dd = 0.0;
            for i in 0..n {
                trace_col(we, e, m, i, m.min(i), m.min(n - 1 - i), &mut dd);
            }

            // The residual sums (`resid`): -y(i) + sum_l b(l,i) c(i+l), l = -mn..=mp.
            let (wx, wy) = (&k.wx[..], k.wy);
            let m1 = m - 1;
            let mut dt = vec![0.0; lanes];
            self.esn.fill(0.0);
            for i in 0..n {
                let (mn, mp) = (m1.min(i), m1.min(n - 1 - i));
                let cb = i * (2 * m - 1) + m1;
                for (d, yv) in dt.iter_mut().zip(&self.y[i * lanes..(i + 1) * lanes]) {
                    *d = -*yv;
                }
                for t in 0..mn + mp + 1 {
                    let bv = b[cb - mn + t];
                    let row = i - mn + t;
                    for (d, cv) in dt.iter_mut().zip(&c[row * lanes..(row + 1) * lanes]) {
                        *d += bv * *cv;
                    }
                }
                for (s, d) in self.esn.iter_mut().zip(&dt) {
                    *s += *d * *d * wx[i] * wy;
                }
            }
            (dp, stat4, dd)
        }
    }

    /// The search's constants.
    const GOLDEN: f64 = 1.618033983;
    const MAX_STEPS: usize = 10_000;
    // The C source writes 999999999999999.88; this is the same double.
    const P_HUGE: f64 = 999_999_999_999_999.9;

    /// GCVSPL for one column, unit weights, modes 1..4 (`md > 0`). Returns the spline
    /// coefficients, or None if the parameter search does not terminate in a sane number of
    /// steps (the Fortran would loop forever).
    #[cfg(test)]
    pub(super) fn fit(
        half_order: usize,
        x: &[f64],
        y: &[f64],
        md: i32,
        val: f64,
    ) -> Option<Vec<f64>> {
        fit_columns(half_order, x, &[y], md, val).pop().flatten()
    }

    /// GCVSPL for each of the columns `ys` on the knots `x` (each as `fit` alone would give
    /// it, bit for bit).
    ///
    /// Woltring's search starts every column at the same smoothing parameter and halves it
    /// while the criterion decreases (label 40 of the Fortran), which for interpolating
    /// splines (`md = 3`, `val = 0`, OpenSim's ExternalForce) is the whole search: the
    /// columns run that phase together, one [`Batch`] step per parameter. A column whose
    /// criterion turns up leaves the batch and goes on alone from label 50.
    pub(super) fn fit_columns(
        half_order: usize,
        x: &[f64],
        ys: &[&[f64]],
        md: i32,
        val: f64,
    ) -> Vec<Option<Vec<f64>>> {
        let k = Knots::new(half_order, x);
        let mut out: Vec<Option<Vec<f64>>> = vec![None; ys.len()];
        if ys.is_empty() {
            return out;
        }
        let mut stat = [0.0; 7];
        if md.abs() == 1 {
            // L100 at p = val.
            let mut batch = Batch::new(&k, ys);
            batch.splc(&k, val);
            for (j, o) in out.iter_mut().enumerate() {
                *o = Some(batch.column(j));
            }
            return out;
        }
        // The columns still halving p, with their criterion at the previous parameter.
        let mut active: Vec<usize> = (0..ys.len()).collect();
        let mut batch = Batch::new(&k, ys);
        let mut r1 = 1.0 / k.el;
        let mut r2 = r1 * 2.0;
        let (dp, _, dd) = batch.splc(&k, r2);
        let mut gf2: Vec<f64> = (0..active.len())
            .map(|j| criterion(&mut stat, md, val, k.n, dd, dp, batch.esn[j]))
            .collect();
        let mut steps = 0usize;
        // L40: decrease p while the criterion decreases.
        while !active.is_empty() {
            steps += 1;
            if steps > MAX_STEPS {
                return out; // the active columns stay None
            }
            let (dp, stat4, dd) = batch.splc(&k, r1);
            let mut stay = Vec::with_capacity(active.len());
            let mut stay_gf = Vec::with_capacity(active.len());
            for (j, &col) in active.iter().enumerate() {
                let gf1 = criterion(&mut stat, md, val, k.n, dd, dp, batch.esn[j]);
                if gf1 > gf2[j] {
                    let mut w = Work::new(&k, ys[col], md, val);
                    out[col] = search_from_l50(&mut w, r1, r2, gf2[j], steps);
                } else if stat4 <= 0.0 {
                    // L100 would refit at this same r1: the solution is this step's.
                    out[col] = Some(batch.column(j));
                } else {
                    stay.push(col);
                    stay_gf.push(gf1);
                }
            }
            if stay.len() != active.len() && !stay.is_empty() {
                let cols: Vec<&[f64]> = stay.iter().map(|&c| ys[c]).collect();
                batch = Batch::new(&k, &cols);
            }
            active = stay;
            gf2 = stay_gf;
            r2 = r1;
            r1 /= 2.0;
        }
        out
    }

    /// The whole search for one column with `Work::splc` only (the Fortran's order of calls,
    /// label 40 included): the reference that `fit_columns` is tested against.
    #[cfg(test)]
    pub(super) fn fit_alone(
        half_order: usize,
        x: &[f64],
        y: &[f64],
        md: i32,
        val: f64,
    ) -> Option<Vec<f64>> {
        let k = Knots::new(half_order, x);
        let mut w = Work::new(&k, y, md, val);
        if md.abs() == 1 {
            w.splc(val);
            return Some(w.c);
        }
        let mut r1 = 1.0 / k.el;
        let mut r2 = r1 * 2.0;
        let mut gf2 = w.splc(r2);
        let mut steps = 0;
        loop {
            steps += 1;
            if steps > MAX_STEPS {
                return None;
            }
            let gf1 = w.splc(r1);
            if gf1 > gf2 {
                return search_from_l50(&mut w, r1, r2, gf2, steps);
            }
            if w.stat[4] <= 0.0 {
                w.splc(r1);
                return Some(w.c);
            }
            r2 = r1;
            gf2 = gf1;
            r1 /= 2.0;
        }
    }

    /// The interpolating limit of each column on the knots `x`: SPLC at the smallest
    /// smoothing parameter the search can reach (`p·el = 1e-15`, where it clamps), one band
    /// decomposition for all columns (see `GcvSpline::interpolating_columns`).
    pub(super) fn interpolating_columns(
        half_order: usize,
        x: &[f64],
        ys: &[&[f64]],
    ) -> Vec<Vec<f64>> {
        if ys.is_empty() {
            return Vec::new();
        }
        let k = Knots::new(half_order, x);
        let mut batch = Batch::new(&k, ys);
        batch.splc(&k, 0.0);
        (0..ys.len()).map(|j| batch.column(j)).collect()
    }

    /// The rest of the search for one column, from label 50 (the criterion rose at `r1`
    /// after falling down to `gf2` at `r2`), with `steps` steps already taken.
    fn search_from_l50(
        w: &mut Work,
        mut r1: f64,
        mut r2: f64,
        mut gf2: f64,
        mut steps: usize,
    ) -> Option<Vec<f64>> {
        let mut r3;
        let mut r4;
        let mut gf3;
        let mut gf4;
        let mut tick = || {
            steps += 1;
            steps <= MAX_STEPS
        };
        'l100: {
            // L50/L60: increase p while the criterion decreases.
            r3 = r2 * 2.0;
            loop {
                if !tick() {
                    return None;
                }
                gf3 = w.splc(r3);
                if gf3 > gf2 {
                    break;
                }
                if w.stat[4] >= P_HUGE {
                    break 'l100;
                }
                // (the Fortran also sets r2 = r3 here; it is overwritten before any use)
                gf2 = gf3;
                r3 *= 2.0;
            }
            // L70/L80: golden-section search between r1 and r2.
            r2 = r3;
            let mut alpha = (r2 - r1) / GOLDEN;
            r4 = r1 + alpha;
            r3 = r2 - alpha;
            gf3 = w.splc(r3);
            gf4 = w.splc(r4);
            loop {
                if !tick() {
                    return None;
                }
                if gf3 <= gf4 {
                    r2 = r4;
                    let err = (r2 - r1) / (r1 + r2);
                    if err * err + 1.0 == 1.0 || err <= 1e-6 {
                        break;
                    }
                    r4 = r3;
                    gf4 = gf3;
                    alpha /= GOLDEN;
                    r3 = r2 - alpha;
                    gf3 = w.splc(r3);
                } else {
                    r1 = r3;
                    let err = (r2 - r1) / (r1 + r2);
                    if err * err + 1.0 == 1.0 || err <= 1e-6 {
                        break;
                    }
                    r3 = r4;
                    gf3 = gf4;
                    alpha /= GOLDEN;
                    r4 = r1 + alpha;
                    gf4 = w.splc(r4);
                }
            }
            // L90
            r1 = (r1 + r2) / 2.0;
        }
        // L100
        w.splc(r1);
        Some(std::mem::take(&mut w.c))
    }

    /// Largest buffer `splder` needs (2 * MAX_GCV_HALF_ORDER, plus the unused index 0).
    const QLEN: usize = 2 * super::MAX_GCV_HALF_ORDER + 1;

    /// SPLDER: the `ider`-th derivative at `t` of the spline of half-order `m` with knots `x`
    /// and coefficients `c`, including its natural polynomial continuation outside the knots.
    pub(super) fn splder(ider: usize, m: usize, t: f64, x: &[f64], c: &[f64]) -> f64 {
        let m2 = 2 * m as isize;
        let ider = ider as isize;
        let k = m2 - ider;
        if k < 1 {
            return 0.0;
        }
        let m = m as isize;
        let n = x.len() as isize;
        // SEARCH: l = 0 if t < x(1), n if t >= x(n), else x(l) <= t < x(l+1).
        let l = x.partition_point(|&xi| xi <= t) as isize;

        let mut q = [0.0f64; QLEN]; // q(1..=2m)
        let qi = |j: isize| {
            debug_assert!(j >= 1 && j <= m2);
            j as usize
        };
        let tt = t;
        let mp1 = m + 1;
        let npm = n + m;
        let m2m1 = m2 - 1;
        let k1 = k - 1;
        let nk = n - k;
        let lk = l - k;
        let lk1 = lk + 1;
        let mut jl = l + 1;
        let ju = l + m2;
        let mut ii = n - m2;
        let mut ml = -l;
        for j in jl..=ju {
            q[qi(j + ml)] = if j >= mp1 && j <= npm {
                c[(j - m - 1) as usize]
            } else {
                0.0
            };
        }

        if ider > 0 {
            jl -= m2;
            ml += m2;
            for i in 1..=ider {
                jl += 1;
                ii += 1;
                let j1 = jl.max(1);
                let j2 = l.min(ii);
                let mi = m2 - i;
                let mut j = j2 + 1;
                if j1 <= j2 {
                    for _ in j1..=j2 {
                        j -= 1;
                        let jm = ml + j;
                        q[qi(jm)] = (q[qi(jm)] - q[qi(jm - 1)]) / (at(x, j + mi) - at(x, j));
                    }
                }
                if jl >= 1 {
                    continue;
                }
                let i1 = i + 1;
                let mut j = ml + 1;
                if i1 <= ml {
                    for _ in i1..=ml {
                        j -= 1;
                        q[qi(j)] = -q[qi(j - 1)];
                    }
                }
            }
            for j in 1..=k {
                q[qi(j)] = q[qi(j + ider)];
            }
        }

        if k1 >= 1 {
            for i in 1..=k1 {
                let nki = nk + i;
                let mut ir = k;
                let mut jj = l;
                let ki = k - i;
                let nki1 = nki + 1;
                if l >= nki1 {
                    for _ in nki1..=l {
                        q[qi(ir)] = q[qi(ir - 1)] + (tt - at(x, jj)) * q[qi(ir)];
                        jj -= 1;
                        ir -= 1;
                    }
                }
                let lk1i = lk1 + i;
                let j1 = lk1i.max(1);
                let j2 = l.min(nki);
                if j1 <= j2 {
                    for _ in j1..=j2 {
                        let xjki = at(x, jj + ki);
                        let z = q[qi(ir)];
                        q[qi(ir)] = z + (xjki - tt) * (q[qi(ir - 1)] - z) / (xjki - at(x, jj));
                        ir -= 1;
                        jj -= 1;
                    }
                }
                if lk1i <= 0 {
                    jj = ki;
                    let lk1i1 = 1 - lk1i;
                    for _ in 1..=lk1i1 {
                        q[qi(ir)] += (at(x, jj) - tt) * q[qi(ir - 1)];
                        jj -= 1;
                        ir -= 1;
                    }
                }
            }
        }

        let mut z = q[qi(k)];
        if ider > 0 {
            for j in k..=m2m1 {
                z *= j as f64;
            }
        }
        z
    }
}

// ---------------------------------------------------------------------------------------------
// Evaluation
// ---------------------------------------------------------------------------------------------

impl Function {
    /// True if `tag` is the element name of a supported OpenSim function type.
    pub fn is_function_tag(tag: &str) -> bool {
        SUPPORTED_TAGS.contains(&tag)
    }

    /// OpenSim class name ("SimmSpline", ...) for messages.
    pub fn type_name(&self) -> &'static str {
        match self {
            Function::Constant(_) => "Constant",
            Function::Linear { .. } => "LinearFunction",
            Function::Polynomial(_) => "PolynomialFunction",
            Function::SimmSpline(_) => "SimmSpline",
            Function::GcvSpline(_) => "GCVSpline",
            Function::PiecewiseLinear(_) => "PiecewiseLinearFunction",
            Function::PiecewiseConstant(_) => "PiecewiseConstantFunction",
            Function::Multiplier { .. } => "MultiplierFunction",
            Function::Sine { .. } => "Sine",
            Function::Step(_) => "StepFunction",
        }
    }

    /// The value at `x` (OpenSim's `calcValue`).
    pub fn value(&self, x: f64) -> f64 {
        match self {
            Function::Constant(v) => *v,
            Function::Linear { slope, intercept } => linear_value(*slope, *intercept, x),
            Function::Polynomial(c) => polynomial(c, 0, x),
            Function::SimmSpline(s) => s.derivs(x)[0],
            Function::GcvSpline(s) => s.deriv(0, x),
            Function::PiecewiseLinear(p) => p.derivs(x)[0],
            Function::PiecewiseConstant(p) => p.value(x),
            Function::Multiplier { inner, scale } => inner.value(x) * scale,
            Function::Sine {
                amplitude,
                omega,
                phase,
                offset,
            } => amplitude * (omega * x + phase).sin() + offset,
            Function::Step(s) => s.derivs(x)[0],
        }
    }

    /// [value, first derivative, second derivative] at x, exactly as OpenSim's `calcValue` and
    /// `calcDerivative` (with 1 and 2 derivative components) give them.
    pub fn derivs(&self, x: f64) -> [f64; 3] {
        match self {
            Function::Constant(v) => [*v, 0.0, 0.0],
            Function::Linear { slope, intercept } => {
                [linear_value(*slope, *intercept, x), *slope, 0.0]
            }
            Function::Polynomial(c) => [
                polynomial(c, 0, x),
                polynomial(c, 1, x),
                polynomial(c, 2, x),
            ],
            Function::SimmSpline(s) => s.derivs(x),
            Function::GcvSpline(s) => [s.deriv(0, x), s.deriv(1, x), s.deriv(2, x)],
            Function::PiecewiseLinear(p) => p.derivs(x),
            Function::PiecewiseConstant(p) => [p.value(x), 0.0, 0.0],
            Function::Multiplier { inner, scale } => {
                let [v, d1, d2] = inner.derivs(x);
                [v * scale, d1 * scale, d2 * scale]
            }
            Function::Sine {
                amplitude,
                omega,
                phase,
                offset,
            } => {
                // Sine::calcDerivative: amplitude*pow(omega,n)*sin(omega*x + phase + n*Pi/2).
                let arg = omega * x + phase;
                [
                    amplitude * arg.sin() + offset,
                    amplitude * omega * (arg + std::f64::consts::PI / 2.0).sin(),
                    amplitude * (omega * omega) * (arg + 2.0 * std::f64::consts::PI / 2.0).sin(),
                ]
            }
            Function::Step(s) => s.derivs(x),
        }
    }

    /// True when the value does not depend on x (Constant, or a Multiplier of a constant, a
    /// LinearFunction of slope 0, a PolynomialFunction with only a constant term, a Sine of
    /// amplitude 0, a StepFunction with equal end values). Splines are never reported constant.
    pub fn is_constant(&self) -> bool {
        match self {
            Function::Constant(_) => true,
            Function::Multiplier { inner, .. } => inner.is_constant(),
            Function::Linear { slope, .. } => *slope == 0.0,
            Function::Polynomial(c) => c.iter().rev().skip(1).all(|&v| v == 0.0),
            Function::Sine { amplitude, .. } => *amplitude == 0.0,
            Function::Step(s) => s.y0 == s.y1,
            _ => false,
        }
    }

    /// True if this is a LinearFunction with slope exactly +1 or -1 (OpenSim's test for a
    /// "pure" rotation/translation axis in CustomJoint; a MultiplierFunction never is).
    pub fn is_unit_linear(&self) -> bool {
        matches!(self, Function::Linear { slope, .. } if *slope == 1.0 || *slope == -1.0)
    }
}

/// `SimTK::Function::Linear::calcValue` for one argument.
#[inline]
fn linear_value(slope: f64, intercept: f64, x: f64) -> f64 {
    let mut value = 0.0;
    value += x * slope;
    value += intercept;
    value
}

/// `SimTK::Function::Polynomial`: value (`order` 0) or derivative, by Horner's scheme with
/// coefficients from the highest order down.
#[inline]
fn polynomial(c: &[f64], order: usize, x: f64) -> f64 {
    let poly_order = c.len() as isize - 1;
    let d = order as isize;
    let mut value = 0.0;
    let mut i = 0isize;
    while i <= poly_order - d {
        let mut coeff = c[i as usize];
        for j in 0..d {
            coeff *= (poly_order - i - j) as f64;
        }
        value = value * x + coeff;
        i += 1;
    }
    value
}

// ---------------------------------------------------------------------------------------------
// Parsing
// ---------------------------------------------------------------------------------------------

/// Reads a list-of-numbers property (absent or empty: no numbers), rejecting non-finite values.
fn finite_list(node: Node, tag: &str, type_name: &str) -> Result<Vec<f64>, ModelError> {
    let Some(c) = xml::child(node, tag) else {
        return Ok(Vec::new());
    };
    let v = xml::f64s(c)?;
    if let Some(i) = v.iter().position(|t| !t.is_finite()) {
        return Err(ModelError::at(
            ModelErrorKind::Invalid,
            c,
            format!("{type_name}: {tag}[{i}] = {} is not finite", v[i]),
        ));
    }
    Ok(v)
}

fn xy(node: Node, type_name: &str) -> Result<(Vec<f64>, Vec<f64>), ModelError> {
    Ok((
        finite_list(node, "x", type_name)?,
        finite_list(node, "y", type_name)?,
    ))
}

/// A tag that names an object (OpenSim objects are CamelCase, properties snake_case).
fn looks_like_object(tag: &str) -> bool {
    tag.chars().next().is_some_and(|c| c.is_ascii_uppercase())
        || SUPPORTED_TAGS.contains(&tag)
        || KNOWN_UNSUPPORTED_TAGS.contains(&tag)
}

impl Function {
    /// Parses the function element itself, e.g. `<SimmSpline name="function">…</SimmSpline>` or
    /// `<MultiplierFunction><function><SimmSpline>…</SimmSpline></function><scale>1.14</scale></MultiplierFunction>`.
    pub fn from_xml(node: Node) -> Result<Function, ModelError> {
        let tag = node.tag_name().name();
        let f = match tag {
            "Constant" => Function::Constant(xml::child_f64_or(node, "value", 0.0)?),
            "LinearFunction" => {
                let c = match xml::child(node, "coefficients") {
                    Some(c) if !xml::text(c).is_empty() => xml::f64s(c)?,
                    _ => vec![1.0, 0.0],
                };
                if c.len() != 2 {
                    return Err(ModelError::at(
                        ModelErrorKind::Invalid,
                        node,
                        format!(
                            "LinearFunction needs 2 coefficients (slope, intercept), found {}",
                            c.len()
                        ),
                    ));
                }
                if c.iter().any(|v| !v.is_finite()) {
                    return Err(ModelError::at(
                        ModelErrorKind::Invalid,
                        node,
                        "LinearFunction coefficients must be finite",
                    ));
                }
                Function::Linear {
                    slope: c[0],
                    intercept: c[1],
                }
            }
            "PolynomialFunction" => {
                let c = match xml::child(node, "coefficients") {
                    Some(_) => finite_list(node, "coefficients", "PolynomialFunction")?,
                    None => vec![1.0],
                };
                if c.is_empty() {
                    return Err(ModelError::at(
                        ModelErrorKind::Invalid,
                        node,
                        "PolynomialFunction needs at least 1 coefficient, found 0",
                    )
                    .with_hint(
                        "coefficients run from the highest order down to the constant term",
                    ));
                }
                Function::Polynomial(c)
            }
            "SimmSpline" | "NaturalCubicSpline" | "natCubicSpline" => {
                let (x, y) = xy(node, "SimmSpline")?;
                Function::SimmSpline(SimmSpline::new(x, y).map_err(|e| e.located(node))?)
            }
            "PiecewiseLinearFunction" => {
                let (x, y) = xy(node, tag)?;
                Function::PiecewiseLinear(PiecewiseLinear::new(x, y).map_err(|e| e.located(node))?)
            }
            "PiecewiseConstantFunction" => {
                let (x, y) = xy(node, tag)?;
                Function::PiecewiseConstant(
                    PiecewiseConstant::new(x, y).map_err(|e| e.located(node))?,
                )
            }
            "GCVSpline" => {
                let half_order = match xml::child(node, "half_order") {
                    Some(c) if !xml::text(c).is_empty() => {
                        let t = xml::text(c);
                        t.parse::<i64>().map_err(|_| {
                            ModelError::at(
                                ModelErrorKind::Invalid,
                                c,
                                format!("half_order '{t}' is not an integer"),
                            )
                        })?
                    }
                    _ => 0,
                };
                if half_order < 1 {
                    return Err(ModelError::at(
                        ModelErrorKind::Invalid,
                        node,
                        format!("GCVSpline: half_order must be at least 1, found {half_order}"),
                    )
                    .with_hint("degree = 2*half_order - 1; half_order 2 is a cubic spline"));
                }
                let error_variance = xml::child_f64_or(node, "error_variance", 0.0)?;
                let (x, y) = xy(node, tag)?;
                // OpenSim reads <weights> (and <coefficients>) but SplineFitter uses unit weights
                // and recomputes the coefficients; only check they are numbers.
                if let Some(wn) = xml::child(node, "weights") {
                    xml::f64s(wn)?;
                }
                if let Some(cn) = xml::child(node, "coefficients") {
                    xml::f64s(cn)?;
                }
                let half_order = usize::try_from(half_order).unwrap_or(usize::MAX);
                Function::GcvSpline(
                    GcvSpline::new(half_order, error_variance, x, y)
                        .map_err(|e| e.located(node))?,
                )
            }
            "MultiplierFunction" => {
                let inner = match xml::child(node, "function") {
                    Some(wrapper) => Function::from_parent_xml(wrapper)?,
                    None => None,
                };
                let Some(inner) = inner else {
                    return Err(ModelError::at(
                        ModelErrorKind::Invalid,
                        node,
                        "MultiplierFunction has no inner function",
                    )
                    .with_hint("expected <function><SomeFunction>…</SomeFunction></function>"));
                };
                let scale = xml::child_f64_or(node, "scale", 1.0)?;
                Function::Multiplier {
                    inner: Box::new(inner),
                    scale,
                }
            }
            "Sine" => Function::Sine {
                amplitude: xml::child_f64_or(node, "amplitude", 1.0)?,
                omega: xml::child_f64_or(node, "omega", 1.0)?,
                phase: xml::child_f64_or(node, "phase", 0.0)?,
                offset: xml::child_f64_or(node, "offset", 0.0)?,
            },
            "StepFunction" => Function::Step(
                Step::new(
                    xml::child_f64_or(node, "transition_start_time", 0.99)?,
                    xml::child_f64_or(node, "transition_end_time", 1.01)?,
                    xml::child_f64_or(node, "start_value", 0.0)?,
                    xml::child_f64_or(node, "end_value", 1.0)?,
                )
                .map_err(|e| e.located(node))?,
            ),
            other => {
                let what = if KNOWN_UNSUPPORTED_TAGS.contains(&other) {
                    format!("the OpenSim function type <{other}> is not supported")
                } else {
                    format!("<{other}> is not a supported function type")
                };
                return Err(ModelError::at(ModelErrorKind::Unsupported, node, what)
                    .with_hint(SUPPORTED_HINT));
            }
        };
        Ok(f)
    }

    /// Parses the single function element found among the element children of `node` (e.g. the
    /// `<TransformAxis>` or `<function>` wrapper, or a MovingPathPoint's `<x_location>`);
    /// Ok(None) if there is none. Children that are properties (lower-case tags such as
    /// `<coordinates>`, `<axis>`) are skipped; any object element (CamelCase tag) is taken
    /// as the function, so an unknown one is reported as unsupported rather than ignored.
    /// Without one, a `<function>` property child (OpenSim 3.x layout) is looked into.
    pub fn from_parent_xml(node: Node) -> Result<Option<Function>, ModelError> {
        let mut found: Option<Node> = None;
        for c in xml::elements(node) {
            if looks_like_object(c.tag_name().name()) {
                if let Some(first) = found {
                    return Err(ModelError::at(
                        ModelErrorKind::Invalid,
                        node,
                        format!(
                            "expected one function, found <{}> and <{}>",
                            first.tag_name().name(),
                            c.tag_name().name()
                        ),
                    ));
                }
                found = Some(c);
            }
        }
        match found {
            Some(f) => Function::from_xml(f).map(Some),
            // OpenSim 3.x files wrap the function of e.g. a TransformAxis in a <function> property.
            None => match xml::child(node, "function") {
                Some(wrapper) => Function::from_parent_xml(wrapper),
                None => Ok(None),
            },
        }
    }

    /// `Constant(value)`.
    pub fn constant(value: f64) -> Function {
        Function::Constant(value)
    }

    /// `LinearFunction(slope, intercept)`.
    pub fn linear(slope: f64, intercept: f64) -> Function {
        Function::Linear { slope, intercept }
    }

    /// A `SimmSpline` through the points (no XML location on errors).
    pub fn simm_spline(x: Vec<f64>, y: Vec<f64>) -> Result<Function, ModelError> {
        SimmSpline::new(x, y).map(Function::SimmSpline)
    }

    /// A `GCVSpline` (degree `2*half_order - 1`) through the points.
    pub fn gcv_spline(
        half_order: usize,
        error_variance: f64,
        x: Vec<f64>,
        y: Vec<f64>,
    ) -> Result<Function, ModelError> {
        GcvSpline::new(half_order, error_variance, x, y).map(Function::GcvSpline)
    }

    /// A `PiecewiseLinearFunction` through the points.
    pub fn piecewise_linear(x: Vec<f64>, y: Vec<f64>) -> Result<Function, ModelError> {
        PiecewiseLinear::new(x, y).map(Function::PiecewiseLinear)
    }

    /// A `PiecewiseConstantFunction` with the points.
    pub fn piecewise_constant(x: Vec<f64>, y: Vec<f64>) -> Result<Function, ModelError> {
        PiecewiseConstant::new(x, y).map(Function::PiecewiseConstant)
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn all_zero_data_fits_to_exact_zeros_as_the_full_search_does() {
        let (mut searched, mut gave_up) = (0, 0);
        for m in 1..=4usize {
            for n in [2 * m, 7, 60, 241] {
                if n < 2 * m {
                    continue;
                }
                let x: Vec<f64> = (0..n).map(|i| 0.001 * i as f64 + 0.37).collect();
                let y = vec![0.0; n];
                for (md, val) in [(3, 0.0), (2, 0.0), (3, 1e-3), (3, 25.0)] {
                    // Where Woltring's search ends, it ends at exact zeros; on long all-zero
                    // columns it may not end at all (it gives up after its step limit), and
                    // the zero spline is still the exact answer for every smoothing parameter.
                    match super::gcvspl::fit(m, &x, &y, md, val) {
                        Some(c) => {
                            searched += 1;
                            assert!(
                                c.iter().all(|v| v.to_bits() == 0),
                                "m {m}, n {n}, md {md}, val {val}: {c:?}"
                            );
                        }
                        None => gave_up += 1,
                    }
                    let ev = if md == 2 { -1.0 } else { val };
                    let f = super::GcvSpline::new(m, ev, x.clone(), y.clone()).unwrap();
                    assert!(f.coefficients.iter().all(|v| v.to_bits() == 0));
                }
            }
        }
        assert!(searched > 0, "the comparison with the search ran");
        println!("all-zero fits: {searched} searched, {gave_up} gave up");
    }

    #[test]
    fn columns_fitted_together_equal_each_fitted_alone_bit_for_bit() {
        // GRF-like columns (smooth, a contact step, noise, a constant, a tiny signal) on
        // regular and irregular knots, for every mode: interpolating (md 3, val 0: the whole
        // search in the shared phase), known variances and GCV (columns leave the batch at
        // different steps and finish alone).
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut noise = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let (mut compared, mut smoothed) = (0, 0);
        for m in 1..=4usize {
            for n in [2 * m, 9, 61, 337] {
                if n < 2 * m {
                    continue;
                }
                let regular: Vec<f64> = (0..n).map(|i| 0.83 + i as f64 / 600.0).collect();
                let mut irregular = vec![0.1];
                for i in 1..n {
                    irregular.push(irregular[i - 1] + 0.002 + 0.001 * (noise() + 0.5));
                }
                for x in [&regular, &irregular] {
                    let cols: Vec<Vec<f64>> = vec![
                        x.iter().map(|t| 700.0 * (7.0 * t).sin()).collect(),
                        x.iter()
                            .map(|t| {
                                if *t < x[n / 2] {
                                    0.0
                                } else {
                                    650.0 + 40.0 * noise()
                                }
                            })
                            .collect(),
                        x.iter().map(|t| 0.2 * t + 0.01 * noise()).collect(),
                        vec![1.5; n],
                        x.iter().map(|t| 1e-9 * (3.0 * t).cos()).collect(),
                    ];
                    let ys: Vec<&[f64]> = cols.iter().map(|c| c.as_slice()).collect();
                    for (md, val) in [(3, 0.0), (3, 1e-4), (3, 25.0), (2, 0.0), (1, 1e-3)] {
                        let together = super::gcvspl::fit_columns(m, x, &ys, md, val);
                        for (j, y) in ys.iter().enumerate() {
                            let alone = super::gcvspl::fit_alone(m, x, y, md, val);
                            let bits = |c: &Option<Vec<f64>>| {
                                c.as_ref()
                                    .map(|c| c.iter().map(|v| v.to_bits()).collect::<Vec<_>>())
                            };
                            assert_eq!(
                                bits(&together[j]),
                                bits(&alone),
                                "m {m}, n {n}, md {md}, val {val}, column {j}"
                            );
                            compared += 1;
                        }
                        if md == 2 && n > 60 {
                            // The GCV fit of the noisy column is not the interpolant: it left
                            // the shared phase and finished alone.
                            let interp = super::gcvspl::fit_alone(m, x, ys[2], 3, 0.0);
                            if together[2] != interp {
                                smoothed += 1;
                            }
                        }
                    }
                }
            }
        }
        assert!(smoothed >= 4, "GCV columns that left the batch: {smoothed}");
        println!("{compared} columns compared, {smoothed} GCV fits that left the batch");
    }

    #[test]
    fn interpolating_limit_agrees_with_the_search_to_rounding() {
        // The limit that `interpolating_columns` evaluates directly against where OpenSim's
        // search (error variance 0) ends, on GRF-like columns: values at and between the knots.
        let mut worst: f64 = 0.0;
        for m in 1..=3usize {
            for n in [2 * m, 9, 61, 337] {
                if n < 2 * m {
                    continue;
                }
                let x: Vec<f64> = (0..n).map(|i| 0.83 + i as f64 / 600.0).collect();
                let cols: Vec<Vec<f64>> = vec![
                    x.iter().map(|t| 700.0 * (7.0 * t).sin() + 40.0).collect(),
                    x.iter()
                        .enumerate()
                        .map(|(i, t)| {
                            if i < n / 2 {
                                0.0
                            } else {
                                650.0 + 30.0 * (90.0 * t).sin()
                            }
                        })
                        .collect(),
                    x.iter().map(|t| 0.2 * t - 0.0075).collect(),
                    vec![-0.0075; n],
                ];
                let ys: Vec<&[f64]> = cols.iter().map(|c| c.as_slice()).collect();
                let limit = GcvSpline::interpolating_columns(m, &x, &ys);
                let searched = GcvSpline::fit_columns(m, 0.0, &x, &ys);
                for (j, (a, b)) in limit.iter().zip(&searched).enumerate() {
                    let (a, b) = (a.as_ref().unwrap(), b.as_ref().unwrap());
                    let scale = cols[j].iter().fold(1e-3f64, |s, v| s.max(v.abs()));
                    for i in 0..2 * n - 1 {
                        let t = if i % 2 == 0 {
                            x[i / 2]
                        } else {
                            0.5 * (x[i / 2] + x[i / 2 + 1])
                        };
                        for order in 0..2 {
                            let d = (a.deriv(order, t) - b.deriv(order, t)).abs();
                            let s = if order == 0 { scale } else { scale * 600.0 };
                            worst = worst.max(d / s);
                        }
                    }
                }
            }
        }
        println!(
            "interpolating limit vs search: largest difference {worst:.1e} of the data's scale"
        );
        assert!(worst < 1e-13, "{worst}"); // measured 1.3e-15
    }

    use super::*;

    fn parse(xml_text: &str) -> Result<Function, ModelError> {
        let doc = roxmltree::Document::parse(xml_text).expect("well-formed test XML");
        Function::from_xml(doc.root_element())
    }

    fn parse_ok(xml_text: &str) -> Function {
        parse(xml_text).unwrap_or_else(|e| panic!("{e}"))
    }

    fn xy_xml(tag: &str, x: &[f64], y: &[f64]) -> String {
        let j = |v: &[f64]| {
            v.iter()
                .map(|t| format!("{t:?}"))
                .collect::<Vec<_>>()
                .join(" ")
        };
        format!("<{tag}><x>{}</x><y>{}</y></{tag}>", j(x), j(y))
    }

    fn gcv_xml(half_order: usize, x: &[f64], y: &[f64]) -> String {
        let j = |v: &[f64]| {
            v.iter()
                .map(|t| format!("{t:?}"))
                .collect::<Vec<_>>()
                .join(" ")
        };
        format!(
            "<GCVSpline><half_order>{half_order}</half_order><x>{}</x><y>{}</y></GCVSpline>",
            j(x),
            j(y)
        )
    }

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol * (1.0 + b.abs())
    }

    fn assert_derivs(f: &Function, x: f64, want: [f64; 3], tol: f64) {
        let got = f.derivs(x);
        for c in 0..3 {
            assert!(
                close(got[c], want[c], tol),
                "{} at {x}: column {c}: got {}, want {}",
                f.type_name(),
                got[c],
                want[c]
            );
        }
    }

    fn err(xml_text: &str) -> ModelError {
        match parse(xml_text) {
            Ok(f) => panic!("expected an error, parsed {f:?}"),
            Err(e) => e,
        }
    }

    fn cubic(t: f64) -> [f64; 3] {
        [
            2.0 * t * t * t - t * t + 0.5 * t - 1.0,
            6.0 * t * t - 2.0 * t + 0.5,
            12.0 * t - 2.0,
        ]
    }

    const IRREGULAR_X: [f64; 7] = [-1.3, -0.71, -0.2, 0.05, 0.6, 1.37, 2.0];

    #[test]
    fn traits() {
        fn check<T: Clone + std::fmt::Debug + PartialEq + Send + Sync>() {}
        check::<Function>();
    }

    #[test]
    fn constant() {
        let f = parse_ok("<Constant name=\"function\"><value>-0.25</value></Constant>");
        assert_eq!(f, Function::Constant(-0.25));
        assert_eq!(f.derivs(3.0), [-0.25, 0.0, 0.0]);
        assert!(f.is_constant() && !f.is_unit_linear());
        assert_eq!(parse_ok("<Constant/>"), Function::Constant(0.0));
    }

    #[test]
    fn linear() {
        let f = parse_ok("<LinearFunction name=\"function\"><coefficients> 2.5 -0.3</coefficients></LinearFunction>");
        assert_derivs(&f, 1.2, [2.5 * 1.2 - 0.3, 2.5, 0.0], 1e-15);
        assert!(!f.is_unit_linear() && !f.is_constant());
        assert!(
            parse_ok("<LinearFunction><coefficients>1 0</coefficients></LinearFunction>")
                .is_unit_linear()
        );
        assert!(
            parse_ok("<LinearFunction><coefficients>-1 0.2</coefficients></LinearFunction>")
                .is_unit_linear()
        );
        // OpenSim's default coefficients are (1, 0).
        assert_eq!(
            parse_ok("<LinearFunction/>"),
            Function::Linear {
                slope: 1.0,
                intercept: 0.0
            }
        );
        // A multiplied unit linear function is not a "pure" axis (OpenSim tests the class).
        let m = parse_ok(
            "<MultiplierFunction><function><LinearFunction><coefficients>1 0</coefficients></LinearFunction></function><scale>2</scale></MultiplierFunction>",
        );
        assert!(!m.is_unit_linear());
        assert_derivs(&m, 0.7, [1.4, 2.0, 0.0], 1e-15);
    }

    #[test]
    fn polynomial_highest_order_first() {
        let f = parse_ok("<PolynomialFunction><coefficients>0.3 -1.2 0.7 2.0</coefficients></PolynomialFunction>");
        for t in [-2.0, -0.3, 0.0, 1.1, 4.0] {
            let want = [
                0.3 * t * t * t - 1.2 * t * t + 0.7 * t + 2.0,
                0.9 * t * t - 2.4 * t + 0.7,
                1.8 * t - 2.4,
            ];
            assert_derivs(&f, t, want, 1e-14);
        }
        let line = parse_ok(
            "<PolynomialFunction><coefficients>1.5 -0.2</coefficients></PolynomialFunction>",
        );
        assert_derivs(&line, 3.0, [4.3, 1.5, 0.0], 1e-15);
        let c = parse_ok("<PolynomialFunction><coefficients>5</coefficients></PolynomialFunction>");
        assert_eq!(c.derivs(9.0), [5.0, 0.0, 0.0]);
        assert!(c.is_constant() && !f.is_constant());
        assert_eq!(
            parse_ok("<PolynomialFunction/>"),
            Function::Polynomial(vec![1.0])
        );
    }

    #[test]
    fn simm_spline_reproduces_a_cubic() {
        let y: Vec<f64> = IRREGULAR_X.iter().map(|&t| cubic(t)[0]).collect();
        let f = parse_ok(&xy_xml("SimmSpline", &IRREGULAR_X, &y));
        for i in 0..=60 {
            let t = -1.3 + 3.3 * i as f64 / 60.0;
            assert_derivs(&f, t, cubic(t), 1e-12);
        }
        for (i, &t) in IRREGULAR_X.iter().enumerate() {
            assert_eq!(f.value(t), y[i], "interpolates knot {i}");
        }
        // Outside: straight continuation with the end slope, zero curvature.
        let (x0, xn) = (IRREGULAR_X[0], IRREGULAR_X[6]);
        let s0 = cubic(x0)[1];
        let sn = cubic(xn)[1];
        assert_derivs(&f, x0 - 0.5, [y[0] - 0.5 * s0, s0, 0.0], 1e-12);
        assert_derivs(&f, xn + 2.0, [y[6] + 2.0 * sn, sn, 0.0], 1e-12);
        // Within OpenSim's 2e-13 of an end knot (from inside) the knot value is returned exactly,
        // with the end curvature; just outside, the extrapolation (curvature 0).
        assert_eq!(f.value(x0 + 1e-13), y[0]);
        assert!(close(f.derivs(x0 + 1e-13)[2], cubic(x0)[2], 1e-10));
        assert_eq!(f.derivs(x0 - 1e-13)[2], 0.0);
    }

    #[test]
    fn simm_spline_small_cases() {
        let two = Function::simm_spline(vec![-1.0, 3.0], vec![2.0, 4.0]).unwrap();
        for t in [-5.0, -1.0, 0.0, 2.5, 3.0, 9.0] {
            assert_derivs(&two, t, [2.0 + 0.5 * (t + 1.0), 0.5, 0.0], 1e-15);
        }
        // Three points: still interpolates and is C2.
        let three = Function::simm_spline(vec![0.0, 1.0, 3.0], vec![1.0, -1.0, 2.0]).unwrap();
        assert_eq!(three.value(1.0), -1.0);
        let (l, r) = (three.derivs(1.0 - 1e-9), three.derivs(1.0 + 1e-9));
        assert!(close(l[1], r[1], 1e-7) && close(l[2], r[2], 1e-6));
        let nat = parse_ok(&xy_xml(
            "NaturalCubicSpline",
            &[0.0, 1.0, 3.0],
            &[1.0, -1.0, 2.0],
        ));
        assert_eq!(nat.type_name(), "SimmSpline");
        assert_eq!(nat, three);
        assert_eq!(
            parse_ok(&xy_xml(
                "natCubicSpline",
                &[0.0, 1.0, 3.0],
                &[1.0, -1.0, 2.0]
            )),
            three
        );
    }

    #[test]
    fn gcv_spline_reproduces_low_order_polynomials() {
        // A natural spline of half order m reproduces polynomials of degree < m.
        let quad = |t: f64| [0.5 * t * t - t + 2.0, t - 1.0, 1.0];
        let y: Vec<f64> = IRREGULAR_X.iter().map(|&t| quad(t)[0]).collect();
        let f = parse_ok(&gcv_xml(3, &IRREGULAR_X, &y));
        assert_eq!(f.type_name(), "GCVSpline");
        for i in 0..=40 {
            let t = -1.3 + 3.3 * i as f64 / 40.0;
            assert_derivs(&f, t, quad(t), 1e-9);
        }
        // Outside the data the natural quintic continues as the quadratic itself.
        assert_derivs(&f, -2.5, quad(-2.5), 1e-8);
        assert_derivs(&f, 3.0, quad(3.0), 1e-8);

        // Cubic (half order 2) on arbitrary data: interpolates, extrapolates linearly.
        let y: Vec<f64> = IRREGULAR_X.iter().map(|&t| (2.0 * t).sin()).collect();
        let g = Function::gcv_spline(2, 0.0, IRREGULAR_X.to_vec(), y.clone()).unwrap();
        for (i, &t) in IRREGULAR_X.iter().enumerate() {
            assert!(close(g.value(t), y[i], 1e-9), "knot {i}");
        }
        let e = g.derivs(2.0);
        assert!(
            close(e[2], 0.0, 1e-9),
            "natural end condition, got {}",
            e[2]
        );
        assert_derivs(&g, 3.0, [e[0] + e[1], e[1], 0.0], 1e-9);
        // Linear (half order 1): interpolating broken line, constant outside, no curvature.
        let h = Function::gcv_spline(1, 0.0, vec![0.0, 1.0, 3.0], vec![1.0, 3.0, 2.0]).unwrap();
        assert_derivs(&h, 0.5, [2.0, 2.0, 0.0], 1e-9);
        assert_derivs(&h, 2.0, [2.5, -0.5, 0.0], 1e-9);
        assert_derivs(&h, -1.0, [1.0, 0.0, 0.0], 1e-9);
        assert_derivs(&h, 5.0, [2.0, 0.0, 0.0], 1e-9);
        // A positive error variance smooths: the curve no longer passes through the points.
        let s = Function::gcv_spline(2, 0.05, IRREGULAR_X.to_vec(), y.clone()).unwrap();
        let dev: f64 = IRREGULAR_X
            .iter()
            .zip(&y)
            .map(|(&t, &v)| (s.value(t) - v).abs())
            .sum();
        assert!(
            dev > 1e-3,
            "smoothing spline should not interpolate ({dev})"
        );
        // Weights are read but, as in OpenSim, not used.
        let xs = "-1.3 -0.71 -0.2 0.05 0.6 1.37 2.0";
        let ys: Vec<String> = y.iter().map(|v| format!("{v:?}")).collect();
        let w = parse_ok(&format!(
            "<GCVSpline><half_order>2</half_order><error_variance>0</error_variance><x>{xs}</x><y>{}</y>\
             <weights>1 2 3 4 5 6 7</weights><coefficients>0 0 0</coefficients></GCVSpline>",
            ys.join(" ")
        ));
        assert_eq!(w, g);
    }

    #[test]
    fn piecewise_linear_slopes() {
        let f = parse_ok(&xy_xml(
            "PiecewiseLinearFunction",
            &[0.0, 1.0, 3.0],
            &[1.0, 3.0, 2.0],
        ));
        assert_derivs(&f, 0.5, [2.0, 2.0, 0.0], 1e-15);
        assert_derivs(&f, 2.0, [2.5, -0.5, 0.0], 1e-15);
        assert_derivs(&f, -1.0, [-1.0, 2.0, 0.0], 1e-15);
        assert_derivs(&f, 5.0, [1.0, -0.5, 0.0], 1e-15);
        assert_eq!(f.value(1.0), 3.0);
        assert_eq!(f.derivs(0.0)[1], 2.0);
        assert_eq!(f.derivs(3.0)[1], -0.5);
    }

    #[test]
    fn piecewise_constant_steps() {
        let f = parse_ok(&xy_xml(
            "PiecewiseConstantFunction",
            &[0.0, 1.0, 3.0],
            &[1.0, 3.0, 2.0],
        ));
        assert_eq!(f.derivs(-1.0), [1.0, 0.0, 0.0]);
        assert_eq!(f.derivs(0.0), [1.0, 0.0, 0.0]);
        assert_eq!(f.derivs(0.5), [1.0, 0.0, 0.0]);
        assert_eq!(f.derivs(2.0), [3.0, 0.0, 0.0]);
        assert_eq!(f.derivs(3.0), [2.0, 0.0, 0.0]);
        assert_eq!(f.derivs(7.0), [2.0, 0.0, 0.0]);
        assert!(!f.is_constant());
    }

    #[test]
    fn sine_and_step() {
        let s = parse_ok("<Sine><amplitude>0.3</amplitude><omega>2.7</omega><phase>-0.4</phase><offset>1.1</offset></Sine>");
        for t in [-1.0f64, 0.0, 0.77] {
            let a: f64 = 2.7 * t - 0.4;
            let want = [
                0.3 * a.sin() + 1.1,
                0.3 * 2.7 * a.cos(),
                -0.3 * 2.7 * 2.7 * a.sin(),
            ];
            assert_derivs(&s, t, want, 1e-14);
        }
        let st = parse_ok(
            "<StepFunction><transition_start_time>-0.5</transition_start_time><transition_end_time>1.5</transition_end_time>\
             <start_value>0.2</start_value><end_value>1.8</end_value></StepFunction>",
        );
        assert_eq!(st.derivs(-0.5), [0.2, 0.0, 0.0]);
        assert_eq!(st.derivs(-3.0), [0.2, 0.0, 0.0]);
        assert_eq!(st.derivs(1.5), [1.8, 0.0, 0.0]);
        // Midway: half the rise; slope 30/16 * (rise / width).
        assert_derivs(&st, 0.5, [1.0, 1.6 / 2.0 * 30.0 / 16.0, 0.0], 1e-14);
        // Defaults: 0 -> 1 between 0.99 and 1.01.
        let d = parse_ok("<StepFunction/>");
        assert_eq!(d.value(0.0), 0.0);
        assert_eq!(d.value(2.0), 1.0);
    }

    #[test]
    fn multiplier_scales_everything() {
        let inner = xy_xml(
            "SimmSpline",
            &IRREGULAR_X,
            &[0.1, 0.4, -0.2, 0.3, 0.0, 0.5, 0.2],
        );
        let m = parse_ok(&format!("<MultiplierFunction name=\"function\"><function>{inner}</function><scale>1.14724</scale></MultiplierFunction>"));
        let f = parse_ok(&inner);
        for t in [-2.0, -0.5, 0.3, 1.9, 4.0] {
            let (a, b) = (m.derivs(t), f.derivs(t));
            for c in 0..3 {
                assert_eq!(a[c], b[c] * 1.14724);
            }
        }
        assert_eq!(m.type_name(), "MultiplierFunction");
        assert!(!m.is_constant());
        let mc = parse_ok("<MultiplierFunction><function><Constant><value>0</value></Constant></function><scale>1.02</scale></MultiplierFunction>");
        assert!(mc.is_constant());
        let unscaled = parse_ok("<MultiplierFunction><function><Constant><value>2</value></Constant></function></MultiplierFunction>");
        assert_eq!(unscaled.value(0.0), 2.0);
    }

    /// Every function's derivatives agree with central differences of its value (and of its
    /// first derivative) away from knots.
    #[test]
    fn derivatives_match_finite_differences() {
        let y = [0.1, 0.4, -0.2, 0.3, 0.0, 0.5, 0.2];
        let mut fs = vec![
            Function::simm_spline(IRREGULAR_X.to_vec(), y.to_vec()).unwrap(),
            parse_ok("<PolynomialFunction><coefficients>0.01 -0.1 0.3 0.2 -1.0 0.5</coefficients></PolynomialFunction>"),
            parse_ok("<Sine><amplitude>0.3</amplitude><omega>2.7</omega><phase>-0.4</phase></Sine>"),
            parse_ok("<StepFunction><transition_start_time>-1</transition_start_time><transition_end_time>2</transition_end_time></StepFunction>"),
            parse_ok("<LinearFunction><coefficients>-0.7 0.1</coefficients></LinearFunction>"),
            Function::piecewise_linear(IRREGULAR_X.to_vec(), y.to_vec()).unwrap(),
        ];
        let (mut gx, mut gy) = (IRREGULAR_X.to_vec(), y.to_vec());
        gx.extend([2.4, 2.9]);
        gy.extend([-0.1, 0.3]);
        for m in 1..=4 {
            fs.push(Function::gcv_spline(m, 0.0, gx.clone(), gy.clone()).unwrap());
        }
        let h = 1e-5;
        for f in &fs {
            for &t in &[-2.2, -1.0, -0.5, 0.3, 0.9, 1.6, 2.2, 2.7, 3.5] {
                if gx.iter().any(|k| (k - t).abs() < 2.0 * h) {
                    continue;
                }
                let d = f.derivs(t);
                let fd1 = (f.value(t + h) - f.value(t - h)) / (2.0 * h);
                let fd2 = (f.derivs(t + h)[1] - f.derivs(t - h)[1]) / (2.0 * h);
                let scale = 1.0 + d[1].abs() + d[2].abs();
                assert!(
                    (fd1 - d[1]).abs() < 1e-6 * scale,
                    "{} d1 at {t}: {} vs fd {fd1}",
                    f.type_name(),
                    d[1]
                );
                assert!(
                    (fd2 - d[2]).abs() < 1e-5 * scale,
                    "{} d2 at {t}: {} vs fd {fd2}",
                    f.type_name(),
                    d[2]
                );
            }
        }
    }

    #[test]
    fn error_mismatched_lengths() {
        let e = err("<SimmSpline name=\"f\"><x>0 1 2</x><y>0 1</y></SimmSpline>");
        assert_eq!(e.kind, ModelErrorKind::Invalid);
        assert!(
            e.message.contains('3') && e.message.contains('2') && e.message.contains("same length"),
            "{e}"
        );
        assert_eq!(e.element.as_deref(), Some("SimmSpline"));
        assert_eq!(e.name.as_deref(), Some("f"));
        assert_eq!(e.line, Some(1));
    }

    #[test]
    fn error_too_few_points() {
        for tag in [
            "SimmSpline",
            "PiecewiseLinearFunction",
            "PiecewiseConstantFunction",
        ] {
            let e = err(&format!("<{tag}><x>0</x><y>1</y></{tag}>"));
            assert_eq!(e.kind, ModelErrorKind::Invalid);
            assert!(
                e.message.contains("at least 2") && e.message.contains("found 1"),
                "{e}"
            );
        }
        let e = err("<SimmSpline/>");
        assert!(
            e.message.contains("at least 2") && e.message.contains("found 0"),
            "{e}"
        );
        let e = err(&gcv_xml(3, &[0.0, 1.0, 2.0, 3.0, 4.0], &[0.0; 5]));
        assert_eq!(e.kind, ModelErrorKind::Invalid);
        assert!(
            e.message.contains("at least 6") && e.message.contains("found 5"),
            "{e}"
        );
        let e = err(&gcv_xml(0, &[0.0, 1.0], &[0.0; 2]));
        assert!(e.message.contains("half_order"), "{e}");
        let e = err("<GCVSpline><x>0 1</x><y>0 1</y></GCVSpline>");
        assert!(e.message.contains("half_order must be at least 1"), "{e}");
        let e = err("<PolynomialFunction><coefficients></coefficients></PolynomialFunction>");
        assert!(e.message.contains("at least 1 coefficient"), "{e}");
        let e = err("<LinearFunction><coefficients>1 2 3</coefficients></LinearFunction>");
        assert!(
            e.message.contains("2 coefficients") && e.message.contains("found 3"),
            "{e}"
        );
    }

    #[test]
    fn error_x_not_increasing() {
        for tag in [
            "SimmSpline",
            "PiecewiseLinearFunction",
            "PiecewiseConstantFunction",
        ] {
            let e = err(&format!("<{tag}><x>0 1 1 2</x><y>0 1 2 3</y></{tag}>"));
            assert_eq!(e.kind, ModelErrorKind::Invalid);
            assert!(
                e.message.contains("strictly increasing") && e.message.contains("x[2]"),
                "{e}"
            );
        }
        let e = err(&gcv_xml(1, &[0.0, 2.0, 1.0], &[0.0; 3]));
        assert!(
            e.message.contains("strictly increasing") && e.message.contains("x[2]"),
            "{e}"
        );
    }

    #[test]
    fn error_non_finite() {
        let e = err("<SimmSpline><x>0 inf 2</x><y>0 1 2</y></SimmSpline>");
        assert_eq!(e.kind, ModelErrorKind::Invalid);
        assert!(
            e.message.contains("x[1]") && e.message.contains("not finite"),
            "{e}"
        );
        assert_eq!(e.element.as_deref(), Some("x"));
        let e = err(
            "<PiecewiseLinearFunction><x>0 1 2</x><y>0 1 -Infinity</y></PiecewiseLinearFunction>",
        );
        assert!(
            e.message.contains("y[2]") && e.message.contains("not finite"),
            "{e}"
        );
        let e = err("<SimmSpline><x>0 nan 2</x><y>0 1 2</y></SimmSpline>");
        assert_eq!(e.kind, ModelErrorKind::Invalid);
        let e = err("<SimmSpline><x>0 one 2</x><y>0 1 2</y></SimmSpline>");
        assert!(e.message.contains("'one'"), "{e}");
        let e = err("<Constant><value>inf</value></Constant>");
        assert_eq!(e.kind, ModelErrorKind::Invalid);
        let e = err("<MultiplierFunction><function><Constant/></function><scale>inf</scale></MultiplierFunction>");
        assert_eq!(e.kind, ModelErrorKind::Invalid);
        let e = err("<StepFunction><transition_start_time>1</transition_start_time><transition_end_time>1</transition_end_time></StepFunction>");
        assert!(e.message.contains("zero-length"), "{e}");
    }

    #[test]
    fn error_unknown_function() {
        for tag in [
            "MultivariatePolynomialFunction",
            "ExpressionBasedFunction",
            "FancySpline",
        ] {
            let e = err(&format!("<{tag} name=\"function\"><x>0 1</x></{tag}>"));
            assert_eq!(e.kind, ModelErrorKind::Unsupported);
            assert!(e.message.contains(tag), "{e}");
            assert!(e.hint.as_deref().unwrap_or("").contains("SimmSpline"));
            assert!(!Function::is_function_tag(tag));
        }
        for tag in [
            "SimmSpline",
            "NaturalCubicSpline",
            "GCVSpline",
            "Constant",
            "MultiplierFunction",
            "Sine",
            "StepFunction",
        ] {
            assert!(Function::is_function_tag(tag), "{tag}");
        }
    }

    #[test]
    fn error_multiplier_without_inner() {
        for xml_text in [
            "<MultiplierFunction><scale>2</scale></MultiplierFunction>",
            "<MultiplierFunction><function/><scale>2</scale></MultiplierFunction>",
        ] {
            let e = err(xml_text);
            assert_eq!(e.kind, ModelErrorKind::Invalid);
            assert!(e.message.contains("no inner function"), "{e}");
        }
        let e = err("<MultiplierFunction><function><Wobble/></function></MultiplierFunction>");
        assert_eq!(e.kind, ModelErrorKind::Unsupported);
        assert!(e.message.contains("Wobble"), "{e}");
    }

    #[test]
    fn from_parent() {
        let doc = roxmltree::Document::parse(
            "<SpatialTransform>\
               <TransformAxis name=\"rotation1\">\
                 <!-- comment -->\
                 <coordinates>knee_angle_r</coordinates>\
                 <axis>0 0 1</axis>\
                 <LinearFunction name=\"function\"><coefficients> 1 0</coefficients></LinearFunction>\
               </TransformAxis>\
               <TransformAxis name=\"rotation2\"><coordinates></coordinates><axis>0 1 0</axis></TransformAxis>\
               <x_location><MultiplierFunction><function><Constant><value>0.1</value></Constant></function>\
                 <scale>2</scale></MultiplierFunction></x_location>\
               <prescribed_function />\
               <TransformAxis name=\"bad\"><axis>0 1 0</axis><StepFunction/><Constant/></TransformAxis>\
               <TransformAxis name=\"odd\"><axis>0 1 0</axis><SineFunction/></TransformAxis>\
               <TransformAxis name=\"v30\"><axis>0 1 0</axis><function><Constant><value>3</value></Constant></function></TransformAxis>\
             </SpatialTransform>",
        )
        .unwrap();
        let kids: Vec<_> = xml::elements(doc.root_element()).collect();
        let f = Function::from_parent_xml(kids[0]).unwrap().unwrap();
        assert!(f.is_unit_linear());
        assert_eq!(Function::from_parent_xml(kids[1]).unwrap(), None);
        let m = Function::from_parent_xml(kids[2]).unwrap().unwrap();
        assert_eq!(m.value(5.0), 0.2);
        assert_eq!(Function::from_parent_xml(kids[3]).unwrap(), None);
        let e = Function::from_parent_xml(kids[4]).unwrap_err();
        assert_eq!(e.kind, ModelErrorKind::Invalid);
        assert!(
            e.message.contains("StepFunction") && e.message.contains("Constant"),
            "{e}"
        );
        let e = Function::from_parent_xml(kids[5]).unwrap_err();
        assert_eq!(e.kind, ModelErrorKind::Unsupported);
        assert!(e.message.contains("SineFunction"), "{e}");
        let old = Function::from_parent_xml(kids[6]).unwrap().unwrap();
        assert_eq!(old, Function::Constant(3.0));
    }

    #[test]
    fn nan_input_does_not_panic() {
        let y = [0.1, 0.4, -0.2, 0.3, 0.0, 0.5, 0.2];
        let fs = [
            Function::simm_spline(IRREGULAR_X.to_vec(), y.to_vec()).unwrap(),
            Function::gcv_spline(2, 0.0, IRREGULAR_X.to_vec(), y.to_vec()).unwrap(),
            Function::piecewise_linear(IRREGULAR_X.to_vec(), y.to_vec()).unwrap(),
            Function::piecewise_constant(IRREGULAR_X.to_vec(), y.to_vec()).unwrap(),
        ];
        for f in &fs {
            assert!(f.value(f64::NAN).is_nan(), "{}", f.type_name());
            assert!(f.derivs(f64::NAN)[0].is_nan());
        }
    }
}
