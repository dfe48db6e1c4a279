//! Where the edges of a polygon (a fluid block, a body's outline) or of a wall polyline cross
//! or touch: the simplicity checks.

/// The orientation of q against the line a → b: 1 left, −1 right, 0 on it.
fn orient(a: (f64, f64), b: (f64, f64), q: (f64, f64)) -> i32 {
    let v = (b.0 - a.0) * (q.1 - a.1) - (b.1 - a.1) * (q.0 - a.0);
    if v > 0.0 {
        1
    } else if v < 0.0 {
        -1
    } else {
        0
    }
}

/// Whether q, on the line through a and b, lies within the segment's box.
fn within(a: (f64, f64), b: (f64, f64), q: (f64, f64)) -> bool {
    q.0 >= a.0.min(b.0) && q.0 <= a.0.max(b.0) && q.1 >= a.1.min(b.1) && q.1 <= a.1.max(b.1)
}

/// The first pair of non-adjacent edges (i, i+1), (j, j+1) that touch or cross, if any. For a
/// `closed` polygon the last point joins the first (edge n − 1); an open polyline has the
/// edges 0..n − 1.
pub(super) fn crossing_edges(p: &[(f64, f64)], closed: bool) -> Option<(usize, usize)> {
    let n = p.len();
    let edges = if closed { n } else { n.saturating_sub(1) };
    for i in 0..edges {
        let (a, b) = (p[i], p[(i + 1) % n]);
        for j in i + 1..edges {
            // adjacent edges share a vertex
            if j == i + 1 || (closed && i == 0 && j == n - 1) {
                continue;
            }
            let (c, d) = (p[j], p[(j + 1) % n]);
            let (o1, o2, o3, o4) = (
                orient(a, b, c),
                orient(a, b, d),
                orient(c, d, a),
                orient(c, d, b),
            );
            let crosses = (o1 * o2 < 0 && o3 * o4 < 0)
                || (o1 == 0 && within(a, b, c))
                || (o2 == 0 && within(a, b, d))
                || (o3 == 0 && within(c, d, a))
                || (o4 == 0 && within(c, d, b));
            if crosses {
                return Some((i, j));
            }
        }
    }
    None
}

/// The first inner point k of an open polyline where it turns straight back: its edges
/// k − 1 → k and k → k + 1 on one line, in opposite directions (the second overlaps the first).
pub(super) fn fold_back(p: &[(f64, f64)]) -> Option<usize> {
    (1..p.len().saturating_sub(1)).find(|&k| {
        let (a, b, c) = (p[k - 1], p[k], p[k + 1]);
        let dot = (b.0 - a.0) * (c.0 - b.0) + (b.1 - a.1) * (c.1 - b.1);
        orient(a, b, c) == 0 && dot < 0.0
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crossings_of_closed_and_open_lines() {
        let bow = [(0.0, 0.0), (1.0, 1.0), (1.0, 0.0), (0.0, 1.0)];
        assert_eq!(crossing_edges(&bow, true), Some((0, 2)));
        assert_eq!(crossing_edges(&bow, false), Some((0, 2)));
        let square = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)];
        assert_eq!(crossing_edges(&square, true), None);
        // open, the same points: no edge joins the last to the first
        assert_eq!(crossing_edges(&square, false), None);
        // a vertex touching a non-adjacent edge
        let touch = [(0.0, 0.0), (2.0, 0.0), (2.0, 1.0), (1.0, 0.0)];
        assert_eq!(crossing_edges(&touch, false), Some((0, 2)));
        // an open line whose end comes back across its start
        let hook = [(0.0, 0.0), (2.0, 0.0), (2.0, 1.0), (1.0, -1.0)];
        assert_eq!(crossing_edges(&hook, false), Some((0, 2)));
        assert_eq!(crossing_edges(&[(0.0, 0.0), (1.0, 0.0)], false), None);
    }

    #[test]
    fn a_line_folding_back_on_itself() {
        assert_eq!(fold_back(&[(0.2, 0.05), (0.4, 0.05), (0.3, 0.05)]), Some(1));
        // straight on, or turning: no fold
        assert_eq!(fold_back(&[(0.2, 0.0), (0.3, 0.0), (0.4, 0.0)]), None);
        assert_eq!(fold_back(&[(0.0, 1.0), (0.0, 0.0), (1.0, 0.0)]), None);
        assert_eq!(fold_back(&[(0.0, 0.0), (1.0, 0.0)]), None);
    }
}
