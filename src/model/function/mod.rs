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

use crate::model::error::{ModelError, ModelErrorKind};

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

/// A faithful port of Simbody's `gcvspl.cpp` (Woltring's GCVSPL): [`gcvspl`].
mod gcvspl;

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

mod parse;

#[cfg(test)]
mod tests {
    use crate::model::xml;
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
