//! Connection lines routed around the components' bodies: orthogonal (horizontal and vertical
//! segments only), keeping [`MARGIN`] diagram units from every body but at the two ports, where
//! the line leaves its body straight out of the port's side.
//!
//! A route is `[a, a + MARGIN·out_a, …, b + MARGIN·out_b, b]`: the first and last segments (the
//! stubs) cross only the margin of their own body; every segment between them keeps out of
//! every body's rectangle inflated by the margin (it may run along the inflated edge). The
//! search first tries the few routes a person would draw (straight, one bend, a step across the
//! middle); when each of them runs through a body, it searches the grid of lines through the
//! stubs' ends and the inflated bodies' edges for the route of least length plus
//! [`BEND_COST`] per bend (Dijkstra's shortest path). When no route keeps clear (a port inside
//! another body's margin), the plain step across the middle is returned.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// The clearance a line keeps from the bodies [diagram units] (a tenth of a 20-unit icon).
pub const MARGIN: f64 = 4.0;

/// What a bend costs, as a length [diagram units]: a longer line with fewer bends is clearer.
pub const BEND_COST: f64 = 12.0;

/// A component's body: its rectangle in the diagram.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Body {
    /// Lower-left corner.
    pub lo: [f64; 2],
    /// Upper-right corner.
    pub hi: [f64; 2],
}

impl Body {
    /// The body centred at `centre` with half width and height `half`.
    pub fn around(centre: [f64; 2], half: [f64; 2]) -> Body {
        Body {
            lo: [centre[0] - half[0], centre[1] - half[1]],
            hi: [centre[0] + half[0], centre[1] + half[1]],
        }
    }

    /// The body grown by `d` on every side.
    pub fn inflated(&self, d: f64) -> Body {
        Body {
            lo: [self.lo[0] - d, self.lo[1] - d],
            hi: [self.hi[0] + d, self.hi[1] + d],
        }
    }

    /// Whether point `p` is inside or on the edge, within `tol`.
    pub fn holds(&self, p: [f64; 2], tol: f64) -> bool {
        (0..2).all(|k| p[k] >= self.lo[k] - tol && p[k] <= self.hi[k] + tol)
    }

    /// Whether the axis-parallel segment `p`–`q` passes through the inside (its edge does not
    /// count).
    pub fn crossed_by(&self, p: [f64; 2], q: [f64; 2]) -> bool {
        const EPS: f64 = 1e-9;
        (0..2).all(|k| p[k].max(q[k]) > self.lo[k] + EPS && p[k].min(q[k]) < self.hi[k] - EPS)
    }

    /// The unit direction out of the body through the side nearest to `p` (a port on its
    /// edge), or none for a port at the centre.
    pub fn outward(&self, p: [f64; 2]) -> [f64; 2] {
        let c = [(self.lo[0] + self.hi[0]) / 2.0, (self.lo[1] + self.hi[1]) / 2.0];
        let half = [(self.hi[0] - self.lo[0]) / 2.0, (self.hi[1] - self.lo[1]) / 2.0];
        let rel = [(p[0] - c[0]) / half[0].max(1e-9), (p[1] - c[1]) / half[1].max(1e-9)];
        if rel[0].abs() < 1e-6 && rel[1].abs() < 1e-6 {
            [0.0, 0.0]
        } else if rel[0].abs() >= rel[1].abs() {
            [rel[0].signum(), 0.0]
        } else {
            [0.0, rel[1].signum()]
        }
    }
}

/// One end of a line: the port's position and the body it sits on (if any).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct End {
    /// The port's position.
    pub at: [f64; 2],
    /// Index of its body in the list of bodies.
    pub body: Option<usize>,
}

/// An orthogonal line from `a` to `b` around `bodies` (see the module notes).
pub fn route(a: End, b: End, bodies: &[Body]) -> Vec<[f64; 2]> {
    let (sa, sb) = (exit(a, b.at, bodies), exit(b, a.at, bodies));
    let walls: Vec<Body> = bodies.iter().map(|b| b.inflated(MARGIN)).collect();
    let clear = |pts: &[[f64; 2]]| pts.windows(2).all(|s| walls.iter().all(|w| !w.crossed_by(s[0], s[1])));
    // the stubs may cross only their own body's margin
    let stub_clear = |e: End, s: [f64; 2]| walls.iter().enumerate().all(|(k, w)| Some(k) == e.body || !w.crossed_by(e.at, s));
    let fallback = || simplify(crate::modelica::export::orthogonal_route(a.at, b.at));
    if !stub_clear(a, sa) || !stub_clear(b, sb) {
        return fallback();
    }
    let inner = if clear(&[sa, sb]) && (sa[0] == sb[0] || sa[1] == sb[1]) {
        Some(vec![sa, sb])
    } else {
        let (mx, my) = ((sa[0] + sb[0]) / 2.0, (sa[1] + sb[1]) / 2.0);
        let candidates = [
            vec![sa, [sb[0], sa[1]], sb],
            vec![sa, [sa[0], sb[1]], sb],
            vec![sa, [mx, sa[1]], [mx, sb[1]], sb],
            vec![sa, [sa[0], my], [sb[0], my], sb],
        ];
        let best = candidates
            .into_iter()
            .filter(|c| clear(c))
            .min_by(|p, q| cost(a, p, b).total_cmp(&cost(a, q, b)));
        best.or_else(|| grid_search(a, sa, sb, b, &walls))
    };
    match inner {
        Some(mut pts) => {
            pts.insert(0, a.at);
            pts.push(b.at);
            simplify(pts)
        }
        None => fallback(),
    }
}

/// Where the line from end `e` (heading for `other`) reaches its body's inflated edge: straight
/// out of the port's side, or — a port at the body's centre (a `Fixed`'s flange) — out of the
/// side facing `other`.
fn exit(e: End, other: [f64; 2], bodies: &[Body]) -> [f64; 2] {
    let Some(body) = e.body.and_then(|k| bodies.get(k)) else {
        return e.at;
    };
    let wall = body.inflated(MARGIN);
    let mut d = body.outward(e.at);
    if d == [0.0, 0.0] {
        let (dx, dy) = (other[0] - e.at[0], other[1] - e.at[1]);
        d = if dx.abs() >= dy.abs() && dx != 0.0 {
            [dx.signum(), 0.0]
        } else if dy != 0.0 {
            [0.0, dy.signum()]
        } else {
            [0.0, 1.0]
        };
    }
    let t = if d[0] > 0.0 {
        wall.hi[0] - e.at[0]
    } else if d[0] < 0.0 {
        e.at[0] - wall.lo[0]
    } else if d[1] > 0.0 {
        wall.hi[1] - e.at[1]
    } else {
        e.at[1] - wall.lo[1]
    };
    [e.at[0] + t * d[0], e.at[1] + t * d[1]]
}

/// Length plus bends of the whole line `a.at`, `inner…`, `b.at`.
fn cost(a: End, inner: &[[f64; 2]], b: End) -> f64 {
    let mut pts = vec![a.at];
    pts.extend_from_slice(inner);
    pts.push(b.at);
    let pts = simplify(pts);
    let length: f64 = pts.windows(2).map(|s| (s[1][0] - s[0][0]).abs() + (s[1][1] - s[0][1]).abs()).sum();
    length + BEND_COST * pts.len().saturating_sub(2) as f64
}

/// Drops repeated points and points in the middle of a straight run.
pub fn simplify(pts: Vec<[f64; 2]>) -> Vec<[f64; 2]> {
    let mut out: Vec<[f64; 2]> = Vec::with_capacity(pts.len());
    for p in pts {
        if out.last() == Some(&p) {
            continue;
        }
        if out.len() >= 2 {
            let (u, v) = (out[out.len() - 2], out[out.len() - 1]);
            if (u[0] == v[0] && v[0] == p[0]) || (u[1] == v[1] && v[1] == p[1]) {
                out.pop();
            }
        }
        out.push(p);
    }
    out
}

/// A search state: grid node and the direction it was reached in (0 along x, 1 along y).
#[derive(Clone, Copy, PartialEq)]
struct Visit {
    cost: f64,
    node: usize,
    dir: usize,
}

impl Eq for Visit {}

impl Ord for Visit {
    fn cmp(&self, other: &Self) -> Ordering {
        // the cheapest first out of the max-heap
        other.cost.total_cmp(&self.cost).then(other.node.cmp(&self.node))
    }
}

impl PartialOrd for Visit {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// The least-cost route from `sa` to `sb` over the grid of lines through them and the walls'
/// edges, none of its segments through a wall; `a`, `b` give the directions the line leaves
/// and enters by.
fn grid_search(a: End, sa: [f64; 2], sb: [f64; 2], b: End, walls: &[Body]) -> Option<Vec<[f64; 2]>> {
    let axis = |k: usize| {
        let mut v: Vec<f64> = vec![sa[k], sb[k]];
        for w in walls {
            v.push(w.lo[k]);
            v.push(w.hi[k]);
        }
        v.sort_by(f64::total_cmp);
        v.dedup();
        v
    };
    let (xs, ys) = (axis(0), axis(1));
    let (nx, ny) = (xs.len(), ys.len());
    let point = |n: usize| [xs[n % nx], ys[n / nx]];
    let find = |p: [f64; 2]| Some(xs.iter().position(|&x| x == p[0])? + nx * ys.iter().position(|&y| y == p[1])?);
    let (start, goal) = (find(sa)?, find(sb)?);
    let free = |p: [f64; 2]| walls.iter().all(|w| !w.crossed_by(p, p));
    // the direction a stub runs in (along x: 0, along y: 1); a port at a centre has none
    let dir_of = |e: End, s: [f64; 2]| {
        if e.at[0] != s[0] {
            Some(0)
        } else if e.at[1] != s[1] {
            Some(1)
        } else {
            None
        }
    };
    let (start_dir, goal_dir) = (dir_of(a, sa), dir_of(b, sb));
    let mut best = vec![[f64::INFINITY; 2]; nx * ny];
    let mut from: Vec<[Option<(usize, usize)>; 2]> = vec![[None; 2]; nx * ny];
    let mut heap = BinaryHeap::new();
    for (dir, start_best) in best[start].iter_mut().enumerate() {
        let c = if start_dir.is_some_and(|d| d != dir) { BEND_COST } else { 0.0 };
        *start_best = c;
        heap.push(Visit { cost: c, node: start, dir });
    }
    while let Some(Visit { cost, node, dir }) = heap.pop() {
        if cost > best[node][dir] {
            continue;
        }
        if node == goal {
            break;
        }
        let (i, j) = (node % nx, node / nx);
        let steps = [
            (i > 0).then(|| (node - 1, 0)),
            (i + 1 < nx).then(|| (node + 1, 0)),
            (j > 0).then(|| (node - nx, 1)),
            (j + 1 < ny).then(|| (node + nx, 1)),
        ];
        for (next, d) in steps.into_iter().flatten() {
            let (p, q) = (point(node), point(next));
            if !free(q) || walls.iter().any(|w| w.crossed_by(p, q)) {
                continue;
            }
            let mut c = cost + (q[0] - p[0]).abs() + (q[1] - p[1]).abs();
            if d != dir {
                c += BEND_COST;
            }
            if next == goal && goal_dir.is_some_and(|g| g != d) {
                c += BEND_COST;
            }
            if c < best[next][d] {
                best[next][d] = c;
                from[next][d] = Some((node, dir));
                heap.push(Visit {
                    cost: c,
                    node: next,
                    dir: d,
                });
            }
        }
    }
    let mut dir = if best[goal][0] <= best[goal][1] { 0 } else { 1 };
    if !best[goal][dir].is_finite() {
        return None;
    }
    let mut node = goal;
    let mut pts = vec![point(goal)];
    while node != start {
        let (prev, d) = from[node][dir]?;
        pts.push(point(prev));
        node = prev;
        dir = d;
    }
    pts.reverse();
    Some(simplify(pts))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every segment between the stubs keeps out of every inflated body; the stubs out of every
    /// other body's; the line is orthogonal and ends on the ports.
    fn assert_clear(route: &[[f64; 2]], a: End, b: End, bodies: &[Body], what: &str) {
        assert_eq!(route.first(), Some(&a.at), "{what}: starts at a");
        assert_eq!(route.last(), Some(&b.at), "{what}: ends at b");
        for s in route.windows(2) {
            assert!(s[0][0] == s[1][0] || s[0][1] == s[1][1], "{what}: {s:?} is not orthogonal");
        }
        let n = route.len() - 1;
        for (k, s) in route.windows(2).enumerate() {
            for (m, body) in bodies.iter().enumerate() {
                // the margin less a hair: running along the inflated edge is allowed
                let wall = body.inflated(MARGIN - 1e-6);
                let own = (k == 0 && a.body == Some(m)) || (k == n - 1 && b.body == Some(m));
                if own {
                    // a stub leaves its own body straight: it never enters the body itself
                    let inner = body.inflated(-1e-6);
                    assert!(!inner.crossed_by(s[0], s[1]), "{what}: segment {k} {s:?} enters its own body {m}");
                } else {
                    assert!(
                        !wall.crossed_by(s[0], s[1]),
                        "{what}: segment {k} {s:?} crosses body {m} {body:?}\n{route:?}"
                    );
                }
            }
        }
    }

    /// A port on side `side` (0 left, 1 right, 2 bottom, 3 top) of body `k`.
    fn port(bodies: &[Body], k: usize, side: usize) -> End {
        let b = bodies[k];
        let c = [(b.lo[0] + b.hi[0]) / 2.0, (b.lo[1] + b.hi[1]) / 2.0];
        let at = match side {
            0 => [b.lo[0], c[1]],
            1 => [b.hi[0], c[1]],
            2 => [c[0], b.lo[1]],
            _ => [c[0], b.hi[1]],
        };
        End { at, body: Some(k) }
    }

    #[test]
    fn a_line_between_two_bodies_in_a_row_goes_around_the_one_between() {
        // three resistors in a row; the outer two connected left port to left port: the line
        // must not run through the middle one (the straight step would)
        let bodies: Vec<Body> = (0..3).map(|k| Body::around([40.0 * k as f64, 0.0], [10.0, 10.0])).collect();
        let (a, b) = (port(&bodies, 0, 1), port(&bodies, 2, 0));
        let r = route(a, b, &bodies);
        assert_clear(&r, a, b, &bodies, "row");
        assert!(r.len() > 2, "not straight through the middle body: {r:?}");
        // the straight line did cross it, so the test can fail
        assert!(bodies[1].crossed_by(a.at, b.at));
    }

    #[test]
    fn routes_keep_clear_of_every_body_over_a_grid_of_layouts() {
        // layouts: a 4 × 3 grid of 20 × 20 bodies (some 20 × 40, some shifted half a step),
        // spacing 40 or 50; every pair of ports on different bodies connected, every side
        let mut checked = 0;
        for spacing in [40.0, 50.0] {
            for variant in 0..4u32 {
                let mut bodies = Vec::new();
                for j in 0..3 {
                    for i in 0..4 {
                        let shift = if variant & 1 == 1 && j % 2 == 1 { spacing / 2.0 } else { 0.0 };
                        let tall = variant & 2 == 2 && (i + j) % 3 == 0;
                        let half = if tall { [10.0, 15.0] } else { [10.0, 10.0] };
                        bodies.push(Body::around([i as f64 * spacing + shift, j as f64 * spacing], half));
                    }
                }
                for ka in 0..bodies.len() {
                    for kb in (ka + 1)..bodies.len() {
                        for (sa, sb) in [(0, 1), (1, 0), (3, 2), (1, 3), (2, 2)] {
                            let (a, b) = (port(&bodies, ka, sa), port(&bodies, kb, sb));
                            let r = route(a, b, &bodies);
                            assert_clear(
                                &r,
                                a,
                                b,
                                &bodies,
                                &format!("spacing {spacing}, variant {variant}, {ka}.{sa} → {kb}.{sb}"),
                            );
                            checked += 1;
                        }
                    }
                }
            }
        }
        assert_eq!(checked, 2 * 4 * 66 * 5);
    }

    #[test]
    fn the_simple_cases_stay_simple() {
        // two bodies side by side, right port to left port at the same height: one straight line
        let bodies = [Body::around([0.0, 0.0], [10.0, 10.0]), Body::around([40.0, 0.0], [10.0, 10.0])];
        let (a, b) = (port(&bodies, 0, 1), port(&bodies, 1, 0));
        assert_eq!(route(a, b, &bodies), vec![[10.0, 0.0], [30.0, 0.0]]);
        // a port without a body (a connector of the model) routes too
        let free = End {
            at: [0.0, 40.0],
            body: None,
        };
        let r = route(free, b, &bodies);
        assert_clear(&r, free, b, &bodies, "free end");
        assert_eq!(
            simplify(vec![[0.0, 0.0], [0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [2.0, 1.0]]),
            vec![[0.0, 0.0], [2.0, 0.0], [2.0, 1.0]]
        );
    }
}
