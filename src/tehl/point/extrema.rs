//! The extrema of a point contact's solution between its nodes (docs/tehl-point.md, "Fine
//! grids"): the node extremum of a field on the uniform grid refined by the parabola through it
//! and its two neighbours along x and, separately, along y, the two corrections added (the
//! vertex of a separable quadratic). A node value is off the true extremum by O(h) in its
//! location and so by O(h²) in its value; the vertex takes the second-order term out where the
//! field is smooth across the three nodes.

/// An extremum between nodes: its value and where it is, in the grid's own units (node
/// index + fraction along x and along y).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Vertex {
    /// The refined value.
    pub value: f64,
    /// Column (x) of the vertex, in nodes.
    pub i: f64,
    /// Row (y) of the vertex, in nodes.
    pub j: f64,
}

/// The parabola through (−1, a), (0, b), (1, d): (its vertex's offset t ∈ [−½, ½], the
/// change of value there). None on a straight line or a vertex beyond the neighbours' midpoints
/// (the node is then not the extremum of its parabola: the node value stands).
fn vertex(a: f64, b: f64, d: f64) -> Option<(f64, f64)> {
    let curv = a - 2.0 * b + d;
    if curv == 0.0 || !curv.is_finite() {
        return None;
    }
    let t = 0.5 * (a - d) / curv;
    (t.abs() <= 0.5).then(|| (t, -0.125 * (d - a) * (d - a) / curv))
}

/// The extremum of `field` (nx × ny, row-major: node (i, j) at j·nx + i) at its node `at`,
/// refined along x and along y; a node on the boundary is not refined in that direction.
pub fn refine(field: &[f64], nx: usize, ny: usize, at: usize) -> Vertex {
    let (i, j) = (at % nx, at / nx);
    let b = field[at];
    let mut v = Vertex {
        value: b,
        i: i as f64,
        j: j as f64,
    };
    if i > 0 && i + 1 < nx {
        if let Some((t, dv)) = vertex(field[at - 1], b, field[at + 1]) {
            v.value += dv;
            v.i += t;
        }
    }
    if j > 0 && j + 1 < ny {
        if let Some((t, dv)) = vertex(field[at - nx], b, field[at + nx]) {
            v.value += dv;
            v.j += t;
        }
    }
    v
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A separable quadratic's vertex is found exactly from any node next to it.
    #[test]
    fn a_quadratic_bowl_is_refined_to_its_vertex() {
        let (nx, ny) = (9, 7);
        let (x0, y0) = (3.3, 4.6);
        let f = |i: usize, j: usize| {
            let (x, y) = (i as f64 - x0, j as f64 - y0);
            0.25 + 0.8 * x * x + 0.3 * y * y
        };
        let field: Vec<f64> = (0..nx * ny).map(|c| f(c % nx, c / nx)).collect();
        let at = (0..nx * ny).fold(0, |b, c| if field[c] < field[b] { c } else { b });
        assert_eq!((at % nx, at / nx), (3, 5));
        let v = refine(&field, nx, ny, at);
        assert!((v.value - 0.25).abs() < 1e-14, "{v:?}");
        assert!(
            (v.i - x0).abs() < 1e-14 && (v.j - y0).abs() < 1e-14,
            "{v:?}"
        );
        // a maximum the same way
        let neg: Vec<f64> = field.iter().map(|x| -x).collect();
        let w = refine(&neg, nx, ny, at);
        assert!((w.value + 0.25).abs() < 1e-14, "{w:?}");
    }

    /// On the boundary, and on a flat line, the node value stands.
    #[test]
    fn a_boundary_or_flat_node_stays() {
        let field = [1.0, 2.0, 3.0, 1.0, 1.0, 1.0];
        let v = refine(&field, 3, 2, 0);
        assert_eq!(v.value, 1.0);
        let v = refine(&field, 3, 2, 4);
        assert_eq!((v.value, v.i), (1.0, 1.0));
    }
}
