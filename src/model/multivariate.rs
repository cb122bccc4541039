//! OpenSim's `MultivariatePolynomialFunction`, and the functions of several arguments a
//! `FunctionBasedPath` computes with ([`PathFunction`]), evaluated as OpenSim 4.6 does.
//!
//! # Terms
//!
//! A polynomial of `dimension` d and `order` o has C(d+o, o) coefficients, one per exponent
//! tuple (e_0, …, e_{d−1}) with Σe ≤ o, ordered as nested loops with the first variable
//! outermost and every exponent ascending (OpenSim's `generateCombinations`). For d = 2, o = 2:
//! 1, x1, x1², x0, x0·x1, x0² — "ascending powers starting from the last component", the
//! reverse of the univariate `PolynomialFunction`'s order.
//!
//! # Evaluation
//!
//! OpenSim does not sum the terms: `SimTKMultivariatePolynomial` builds, once, a greedy
//! multivariate Horner scheme (Ceberio & Kreinovich 2004) of the terms with nonzero
//! coefficients, and a separate one of each first partial derivative (the derivative polynomial
//! with coefficients c·e). A polynomial of order ≥ 2 is split on the variable that appears in
//! the most terms (the first such variable on ties) into `left + x_v·right`, where `left` holds
//! the terms without x_v and `right` the others with x_v's exponent lowered by one; a
//! polynomial of order 1 is `c_0 + Σ_j c_j·x_j` summed in variable order (zero coefficients
//! included), one of order 0 its constant (0 when absent). [`MultivariatePolynomial`] builds the
//! same trees and evaluates them with the same operations in the same order. Only first
//! derivatives exist (`getMaxDerivativeOrder` = 1).

use roxmltree::Node;

use crate::model::error::{ModelError, ModelErrorKind};
use crate::model::function::Function;
use crate::model::xml;

use ModelErrorKind::{Invalid, Unsupported};

/// Largest `dimension` accepted (a FunctionBasedPath needs at most twice its coordinates).
pub const MAX_DIMENSION: usize = 64;

/// One node of a Horner scheme.
#[derive(Debug, Clone, PartialEq)]
enum HornerNode {
    /// `constant + Σ_j linear[j]·x_j` (OpenSim's MonomialNode; `linear` is empty at order 0).
    Affine { constant: f64, linear: Vec<f64> },
    /// `left + x_var·right` (OpenSim's FactorNode).
    Factor {
        left: usize,
        right: usize,
        var: usize,
    },
}

/// A Horner scheme: its nodes, the root last.
#[derive(Debug, Clone, PartialEq)]
struct Horner {
    nodes: Vec<HornerNode>,
}

/// A sparse polynomial: (exponents, coefficient) of its terms, no two with equal exponents.
type Terms = Vec<(Vec<u32>, f64)>;

impl Horner {
    /// The greedy scheme of `terms` over `dimension` variables.
    fn build(dimension: usize, terms: &Terms) -> Horner {
        let mut nodes = Vec::new();
        Self::push(dimension, terms, &mut nodes);
        Horner { nodes }
    }

    /// Appends the scheme of `terms` to `nodes`; returns its root.
    fn push(dimension: usize, terms: &Terms, nodes: &mut Vec<HornerNode>) -> usize {
        let order = terms
            .iter()
            .map(|(e, _)| e.iter().sum::<u32>())
            .max()
            .unwrap_or(0);
        let constant = terms
            .iter()
            .find(|(e, _)| e.iter().all(|&k| k == 0))
            .map_or(0.0, |t| t.1);
        let node = match order {
            0 => HornerNode::Affine {
                constant,
                linear: Vec::new(),
            },
            1 => {
                let mut linear = vec![0.0; dimension];
                for (e, c) in terms {
                    if let Some(j) = e.iter().position(|&k| k == 1) {
                        linear[j] = *c;
                    }
                }
                HornerNode::Affine { constant, linear }
            }
            _ => {
                let mut var = 0;
                let mut max_count = 0;
                for v in 0..dimension {
                    let count = terms.iter().filter(|(e, _)| e[v] > 0).count();
                    if count > max_count {
                        max_count = count;
                        var = v;
                    }
                }
                let (mut left, mut right) = (Terms::new(), Terms::new());
                for (e, c) in terms {
                    if e[var] == 0 {
                        left.push((e.clone(), *c));
                    } else {
                        let mut e = e.clone();
                        e[var] -= 1;
                        right.push((e, *c));
                    }
                }
                let left = Self::push(dimension, &left, nodes);
                let right = Self::push(dimension, &right, nodes);
                HornerNode::Factor { left, right, var }
            }
        };
        nodes.push(node);
        nodes.len() - 1
    }

    fn value(&self, x: &impl Fn(usize) -> f64) -> f64 {
        self.node_value(self.nodes.len() - 1, x)
    }

    fn node_value(&self, node: usize, x: &impl Fn(usize) -> f64) -> f64 {
        match &self.nodes[node] {
            HornerNode::Affine { constant, linear } => {
                let mut result = *constant;
                for (j, c) in linear.iter().enumerate() {
                    result += c * x(j);
                }
                result
            }
            HornerNode::Factor { left, right, var } => {
                self.node_value(*left, x) + x(*var) * self.node_value(*right, x)
            }
        }
    }
}

/// OpenSim's `MultivariatePolynomialFunction`: value and first partial derivatives.
#[derive(Debug, Clone, PartialEq)]
pub struct MultivariatePolynomial {
    dimension: usize,
    order: usize,
    coefficients: Vec<f64>,
    /// Exponents of term i: `exponents[i*dimension..(i+1)*dimension]`.
    exponents: Vec<u32>,
    value: Horner,
    /// The scheme of ∂/∂x_i, per variable.
    derivatives: Vec<Horner>,
}

/// C(n, k), or None when it does not fit in a usize.
fn binomial(n: usize, k: usize) -> Option<usize> {
    let mut c: u128 = 1;
    for i in 0..k {
        c = c.checked_mul((n - i) as u128)? / (i as u128 + 1);
    }
    usize::try_from(c).ok()
}

/// Exponent tuples of all terms of `dimension` variables up to `order`, in OpenSim's order.
fn term_exponents(dimension: usize, order: usize) -> Vec<u32> {
    fn push(
        current: &mut Vec<u32>,
        sum: usize,
        dimension: usize,
        order: usize,
        out: &mut Vec<u32>,
    ) {
        if current.len() == dimension {
            out.extend_from_slice(current);
            return;
        }
        for e in 0..=order - sum {
            current.push(e as u32);
            push(current, sum + e, dimension, order, out);
            current.pop();
        }
    }
    let mut out = Vec::new();
    push(
        &mut Vec::with_capacity(dimension),
        0,
        dimension,
        order,
        &mut out,
    );
    out
}

impl MultivariatePolynomial {
    /// The polynomial of `dimension` variables and `order` with `coefficients` in OpenSim's term
    /// order (C(dimension + order, order) of them, finite).
    pub fn new(dimension: usize, order: usize, coefficients: Vec<f64>) -> Result<Self, String> {
        if dimension > MAX_DIMENSION {
            return Err(format!(
                "dimension {dimension} is larger than the {MAX_DIMENSION} supported"
            ));
        }
        let n = binomial(dimension + order, order);
        if n != Some(coefficients.len()) {
            return Err(match n {
                Some(n) => format!(
                    "dimension {dimension} and order {order} need {n} coefficients, found {}",
                    coefficients.len()
                ),
                None => format!(
                    "dimension {dimension} and order {order} need more coefficients than can \
                     be stored, found {}",
                    coefficients.len()
                ),
            });
        }
        if let Some(i) = coefficients.iter().position(|c| !c.is_finite()) {
            return Err(format!(
                "coefficients[{i}] = {} is not finite",
                coefficients[i]
            ));
        }
        let exponents = term_exponents(dimension, order);
        let terms: Terms = coefficients
            .iter()
            .enumerate()
            .filter(|(_, c)| **c != 0.0)
            .map(|(i, c)| (exponents[i * dimension..(i + 1) * dimension].to_vec(), *c))
            .collect();
        let value = Horner::build(dimension, &terms);
        let derivatives = (0..dimension)
            .map(|v| Horner::build(dimension, &derivative_terms(&terms, v)))
            .collect();
        Ok(MultivariatePolynomial {
            dimension,
            order,
            coefficients,
            exponents,
            value,
            derivatives,
        })
    }

    /// Parses `<MultivariatePolynomialFunction>` (`coefficients`, `dimension`, `order`; absent
    /// properties take OpenSim's defaults: none, 0, 0).
    pub fn from_xml(node: Node) -> Result<Self, ModelError> {
        let int = |tag: &str| -> Result<usize, ModelError> {
            let Some(c) = xml::child(node, tag) else {
                return Ok(0);
            };
            let t = xml::text(c);
            if t.is_empty() {
                return Ok(0);
            }
            let v: i64 = t.parse().map_err(|_| {
                ModelError::at(Invalid, c, format!("{tag} '{t}' is not an integer"))
            })?;
            usize::try_from(v)
                .map_err(|_| ModelError::at(Invalid, c, format!("{tag} {v} is negative")))
        };
        let dimension = int("dimension")?;
        let order = int("order")?;
        let coefficients = match xml::child(node, "coefficients") {
            Some(c) => xml::f64s(c)?,
            None => Vec::new(),
        };
        MultivariatePolynomial::new(dimension, order, coefficients).map_err(|e| {
            ModelError::at(
                Invalid,
                node,
                format!("MultivariatePolynomialFunction: {e}"),
            )
            .with_hint(
                "terms run over exponents (e_0, …, e_{d-1}) with Σe ≤ order, the first \
                     variable's exponent outermost, every exponent ascending",
            )
        })
    }

    pub fn dimension(&self) -> usize {
        self.dimension
    }

    pub fn order(&self) -> usize {
        self.order
    }

    pub fn coefficients(&self) -> &[f64] {
        &self.coefficients
    }

    /// The exponents of term `i` (one per variable).
    pub fn term(&self, i: usize) -> &[u32] {
        &self.exponents[i * self.dimension..(i + 1) * self.dimension]
    }

    /// The value at `x` (length `dimension`), as OpenSim's `calcValue`.
    pub fn value(&self, x: &[f64]) -> f64 {
        self.value_with(&|i| x[i])
    }

    /// The value with argument i given by `x(i)`.
    pub fn value_with(&self, x: &impl Fn(usize) -> f64) -> f64 {
        self.value.value(x)
    }

    /// ∂/∂x_i at `x`, as OpenSim's `calcDerivative({i}, x)`.
    pub fn derivative(&self, i: usize, x: &[f64]) -> f64 {
        self.derivative_with(i, &|k| x[k])
    }

    /// ∂/∂x_i with argument k given by `x(k)`.
    pub fn derivative_with(&self, i: usize, x: &impl Fn(usize) -> f64) -> f64 {
        self.derivatives[i].value(x)
    }

    /// The gradient at `x` into `out` (length `dimension`).
    pub fn gradient(&self, x: &[f64], out: &mut [f64]) {
        for (i, g) in out.iter_mut().enumerate() {
            *g = self.derivative(i, x);
        }
    }

    /// The terms with nonzero coefficients.
    fn terms(&self) -> Terms {
        self.coefficients
            .iter()
            .enumerate()
            .filter(|(_, c)| **c != 0.0)
            .map(|(i, c)| (self.term(i).to_vec(), *c))
            .collect()
    }

    /// Dense coefficients of `terms` as a polynomial of `dimension` and `order`.
    fn dense(terms: &Terms, dimension: usize, order: usize) -> Vec<f64> {
        let exponents = term_exponents(dimension, order);
        let n = exponents.len() / dimension.max(1);
        let n = if dimension == 0 { 1 } else { n };
        (0..n)
            .map(|i| {
                let e = &exponents[i * dimension..(i + 1) * dimension];
                terms.iter().find(|(t, _)| t == e).map_or(0.0, |t| t.1)
            })
            .collect()
    }

    /// ∂/∂x_i as a polynomial of the same dimension and order − 1, optionally negated
    /// (OpenSim's `generateDerivativeFunction`, which PolynomialPathFitter uses for moment arm
    /// functions). None at order 0 (OpenSim has no such function).
    pub fn derivative_function(&self, i: usize, negate: bool) -> Option<MultivariatePolynomial> {
        if self.order == 0 || i >= self.dimension {
            return None;
        }
        let mut c = Self::dense(
            &derivative_terms(&self.terms(), i),
            self.dimension,
            self.order - 1,
        );
        if negate {
            c.iter_mut().for_each(|v| *v = -*v);
        }
        MultivariatePolynomial::new(self.dimension, self.order - 1, c).ok()
    }

    /// Σ_i ∂f/∂x_i · ẋ_i as a polynomial of (x, ẋ), dimension 2d and the same order (OpenSim's
    /// `generatePartialVelocityFunction`, PolynomialPathFitter's lengthening speed function).
    pub fn partial_velocity_function(&self) -> Option<MultivariatePolynomial> {
        let d = self.dimension;
        if 2 * d > MAX_DIMENSION {
            return None;
        }
        let terms = self.terms();
        let mut sum = Terms::new();
        for i in 0..d {
            for (e, c) in derivative_terms(&terms, i) {
                let mut e2 = e;
                e2.resize(2 * d, 0);
                e2[d + i] += 1;
                match sum.iter_mut().find(|(t, _)| *t == e2) {
                    Some(t) => t.1 += c,
                    None => sum.push((e2, c)),
                }
            }
        }
        let c = Self::dense(&sum, 2 * d, self.order);
        MultivariatePolynomial::new(2 * d, self.order, c).ok()
    }
}

/// The terms of ∂/∂x_v: the terms containing x_v, its exponent lowered by one, the coefficient
/// times the old exponent (OpenSim's `getDerivative`).
fn derivative_terms(terms: &Terms, v: usize) -> Terms {
    terms
        .iter()
        .filter(|(e, _)| e[v] > 0)
        .map(|(e, c)| {
            let mut d = e.clone();
            d[v] -= 1;
            (d, c * f64::from(e[v]))
        })
        .collect()
}

/// A function of the coordinates (and speeds) of a FunctionBasedPath.
#[derive(Debug, Clone, PartialEq)]
pub enum PathFunction {
    /// `MultivariatePolynomialFunction`.
    Polynomial(MultivariatePolynomial),
    /// `LinearFunction` with n + 1 coefficients, n ≠ 1 (`SimTK::Function::Linear`:
    /// Σ c_i·x_i + c_n, summed from 0).
    Linear(Vec<f64>),
    /// A one-argument OpenSim function (its argument is the first).
    OneArgument(Function),
    /// `MultiplierFunction` around a function of several arguments.
    Scaled {
        inner: Box<PathFunction>,
        scale: f64,
    },
}

/// OpenSim's `getArgumentSize` of a one-argument-family function: Constant takes none.
fn one_argument_size(f: &Function) -> usize {
    match f {
        Function::Constant(_) => 0,
        Function::Multiplier { inner, .. } => one_argument_size(inner),
        _ => 1,
    }
}

impl PathFunction {
    /// Parses a function element: `MultivariatePolynomialFunction`, `LinearFunction` (any
    /// number of coefficients), `MultiplierFunction` (around any of these), or any
    /// one-argument function [`Function::from_xml`] reads.
    pub fn from_xml(node: Node) -> Result<PathFunction, ModelError> {
        match node.tag_name().name() {
            "MultivariatePolynomialFunction" => {
                MultivariatePolynomial::from_xml(node).map(PathFunction::Polynomial)
            }
            "LinearFunction" => {
                let c = match xml::child(node, "coefficients") {
                    Some(c) if !xml::text(c).is_empty() => xml::f64s(c)?,
                    _ => vec![1.0, 0.0],
                };
                if c.len() == 2 {
                    return Function::from_xml(node).map(PathFunction::OneArgument);
                }
                if c.is_empty() {
                    return Err(ModelError::at(
                        Invalid,
                        node,
                        "LinearFunction needs at least 1 coefficient, found 0",
                    ));
                }
                if c.iter().any(|v| !v.is_finite()) {
                    return Err(ModelError::at(
                        Invalid,
                        node,
                        "LinearFunction coefficients must be finite",
                    ));
                }
                Ok(PathFunction::Linear(c))
            }
            "MultiplierFunction" => {
                let inner = xml::child(node, "function")
                    .and_then(|w| xml::elements(w).next())
                    .ok_or_else(|| {
                        ModelError::at(Invalid, node, "MultiplierFunction has no inner function")
                            .with_hint(
                                "expected <function><SomeFunction>…</SomeFunction></function>",
                            )
                    })?;
                let scale = xml::child_f64_or(node, "scale", 1.0)?;
                Ok(match PathFunction::from_xml(inner)? {
                    PathFunction::OneArgument(f) => {
                        PathFunction::OneArgument(Function::Multiplier {
                            inner: Box::new(f),
                            scale,
                        })
                    }
                    other => PathFunction::Scaled {
                        inner: Box::new(other),
                        scale,
                    },
                })
            }
            "ExpressionBasedFunction" => Err(ModelError::at(
                Unsupported,
                node,
                "ExpressionBasedFunction is not supported in a FunctionBasedPath",
            )
            .with_hint("use a MultivariatePolynomialFunction")),
            _ => Function::from_xml(node).map(PathFunction::OneArgument),
        }
    }

    /// OpenSim's `getArgumentSize`.
    pub fn argument_size(&self) -> usize {
        match self {
            PathFunction::Polynomial(p) => p.dimension(),
            PathFunction::Linear(c) => c.len() - 1,
            PathFunction::OneArgument(f) => one_argument_size(f),
            PathFunction::Scaled { inner, .. } => inner.argument_size(),
        }
    }

    /// OpenSim class name, for messages.
    pub fn type_name(&self) -> &'static str {
        match self {
            PathFunction::Polynomial(_) => "MultivariatePolynomialFunction",
            PathFunction::Linear(_) => "LinearFunction",
            PathFunction::OneArgument(f) => f.type_name(),
            PathFunction::Scaled { .. } => "MultiplierFunction",
        }
    }

    /// The value with argument i given by `x(i)` (`calcValue`).
    pub fn value_with(&self, x: &impl Fn(usize) -> f64) -> f64 {
        match self {
            PathFunction::Polynomial(p) => p.value_with(x),
            PathFunction::Linear(c) => {
                let n = c.len() - 1;
                let mut v = 0.0;
                for (i, ci) in c[..n].iter().enumerate() {
                    v += x(i) * ci;
                }
                v + c[n]
            }
            PathFunction::OneArgument(f) => f.value(x(0)),
            PathFunction::Scaled { inner, scale } => inner.value_with(x) * scale,
        }
    }

    /// ∂/∂x_i with argument k given by `x(k)` (`calcDerivative({i}, x)`).
    pub fn derivative_with(&self, i: usize, x: &impl Fn(usize) -> f64) -> f64 {
        match self {
            PathFunction::Polynomial(p) => p.derivative_with(i, x),
            PathFunction::Linear(c) => c[i],
            PathFunction::OneArgument(f) => f.derivs(x(0))[1],
            PathFunction::Scaled { inner, scale } => inner.derivative_with(i, x) * scale,
        }
    }

    /// The value at `x`.
    pub fn value(&self, x: &[f64]) -> f64 {
        self.value_with(&|i| x[i])
    }

    /// ∂/∂x_i at `x`.
    pub fn derivative(&self, i: usize, x: &[f64]) -> f64 {
        self.derivative_with(i, &|k| x[k])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn term_order_is_opensims() {
        // The table of MultivariatePolynomialFunction.h (dimension 3, order 3).
        let e = term_exponents(3, 3);
        let table: [[u32; 3]; 20] = [
            [0, 0, 0],
            [0, 0, 1],
            [0, 0, 2],
            [0, 0, 3],
            [0, 1, 0],
            [0, 1, 1],
            [0, 1, 2],
            [0, 2, 0],
            [0, 2, 1],
            [0, 3, 0],
            [1, 0, 0],
            [1, 0, 1],
            [1, 0, 2],
            [1, 1, 0],
            [1, 1, 1],
            [1, 2, 0],
            [2, 0, 0],
            [2, 0, 1],
            [2, 1, 0],
            [3, 0, 0],
        ];
        assert_eq!(e.len(), 60);
        for (i, t) in table.iter().enumerate() {
            assert_eq!(&e[3 * i..3 * i + 3], t, "term {i}");
        }
        assert_eq!(binomial(5, 2), Some(10));
        assert_eq!(term_exponents(0, 4), Vec::<u32>::new());
    }

    #[test]
    fn value_and_derivatives_of_a_small_polynomial() {
        // 1 + 2 x1 + 3 x1² + 4 x0 + 5 x0 x1 + 6 x0²
        let p = MultivariatePolynomial::new(2, 2, vec![1., 2., 3., 4., 5., 6.]).unwrap();
        let (x0, x1) = (0.3, -0.7);
        let v = 1. + 2. * x1 + 3. * x1 * x1 + 4. * x0 + 5. * x0 * x1 + 6. * x0 * x0;
        assert!((p.value(&[x0, x1]) - v).abs() < 1e-14);
        assert!((p.derivative(0, &[x0, x1]) - (4. + 5. * x1 + 12. * x0)).abs() < 1e-14);
        assert!((p.derivative(1, &[x0, x1]) - (2. + 6. * x1 + 5. * x0)).abs() < 1e-14);
        // OpenSim's generated functions (printed by OpenSim 4.6).
        let d0 = p.derivative_function(0, true).unwrap();
        assert_eq!(d0.coefficients(), &[-4., -5., -12.]);
        let d1 = p.derivative_function(1, true).unwrap();
        assert_eq!(d1.coefficients(), &[-2., -6., -5.]);
        let pv = p.partial_velocity_function().unwrap();
        assert_eq!(
            pv.coefficients(),
            &[0., 2., 0., 4., 0., 0., 0., 6., 5., 0., 0., 5., 12., 0., 0.]
        );
    }

    #[test]
    fn wrong_counts_are_refused() {
        let e = MultivariatePolynomial::new(2, 2, vec![1.; 5]).unwrap_err();
        assert!(e.contains("need 6 coefficients, found 5"), "{e}");
        let e = MultivariatePolynomial::new(0, 0, vec![]).unwrap_err();
        assert!(e.contains("need 1 coefficients, found 0"), "{e}");
        let e = MultivariatePolynomial::new(1, 1, vec![1., f64::INFINITY]).unwrap_err();
        assert!(e.contains("not finite"), "{e}");
        // a constant polynomial of no variables is fine
        let p = MultivariatePolynomial::new(0, 0, vec![2.5]).unwrap();
        assert_eq!(p.value(&[]), 2.5);
    }
}
