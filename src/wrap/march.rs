//! Marching triangles: the iso-line of a per-vertex field through a set of triangles, joined
//! into loops.

use glam::DVec3;

use super::surface::Surface;

/// A point of a contour, on the mesh edge from a vertex outside the contour (toward the covered
/// side, or on it) to one inside (toward the centre). On the outer boundary both are the
/// boundary vertex itself.
#[derive(Clone, Copy, Debug)]
pub(crate) struct EdgePoint {
    pub out: u32,
    pub inn: u32,
    pub pos: DVec3,
}

/// Buffers [`trace`] works in, kept from one call to the next.
#[derive(Default)]
pub(crate) struct Scratch {
    /// The point on each edge met so far in this call.
    edge_points: EdgePoints,
    points: Vec<EdgePoint>,
    /// Up to two segments meet at a point; `links[p]` are the points joined to it.
    links: Vec<[u32; 2]>,
    segments: Vec<(u32, u32)>,
    visited: Vec<bool>,
    starts: Vec<usize>,
    cycles: Vec<usize>,
    /// The loops' points one after the other, loop `l` at `walks[walk_start[l]..walk_start[l + 1]]`.
    walks: Vec<u32>,
    walk_start: Vec<usize>,
    at: Vec<u32>,
    which: Vec<u32>,
    votes: Vec<i64>,
}

/// The points found on edges in one call of [`trace`], by edge: an open-addressing table keyed
/// by the edge's corners. A round's contour crosses a few hundred edges, so a table of its own
/// size costs less than a slot per surface edge (to fill at the start and to find the edge's
/// number in a neighbour list for each point); an entry counts only where it carries the
/// call's number, so the table is never cleared.
#[derive(Default)]
struct EdgePoints {
    slots: Vec<Slot>,
    /// log2 of the number of slots.
    bits: u32,
    call: u32,
}

#[derive(Clone, Copy, Default)]
struct Slot {
    key: u64,
    point: u32,
    call: u32,
}

impl EdgePoints {
    /// Starts a call that will hold at most `room` points.
    fn begin(&mut self, room: usize) {
        // At most half full, so a search ends after a probe or two.
        let want = (2 * room).next_power_of_two().max(64);
        if self.slots.len() < want || self.call == u32::MAX {
            self.slots.clear();
            self.slots.resize(want, Slot::default());
            self.bits = want.trailing_zeros();
            self.call = 0;
        }
        self.call += 1;
    }

    /// The point on the edge `a`–`b`: the one found before in this call, else `new()`'s.
    #[inline(always)]
    fn get_or(&mut self, a: u32, b: u32, new: impl FnOnce() -> u32) -> u32 {
        let key = if a < b {
            ((a as u64) << 32) | b as u64
        } else {
            ((b as u64) << 32) | a as u64
        };
        let mask = self.slots.len() - 1;
        // Fibonacci hashing: the top bits of the key times 2^64 / φ.
        let mut i = (key.wrapping_mul(0x9e37_79b9_7f4a_7c15) >> (64 - self.bits)) as usize;
        loop {
            let slot = &mut self.slots[i];
            if slot.call != self.call {
                let point = new();
                *slot = Slot {
                    key,
                    point,
                    call: self.call,
                };
                return point;
            }
            if slot.key == key {
                return slot.point;
            }
            i = (i + 1) & mask;
        }
    }
}

/// Traces the iso-line between the vertices inside and the others, through the triangles
/// `candidates`, each with the mask of its corners inside (bit `i` for corner `i`): every
/// triangle with corners on both sides must be among them, in the order their points are to be
/// found (a triangle with all its corners on one side is passed over). `crossing(out, inn)`
/// places the iso-line's point on the edge from an outside to an inside vertex.
///
/// Returns closed loops, each running with the inside to its left seen from the side the
/// triangles' winding faces (the convention of a patch's boundary). `scratch` may come from any
/// earlier call.
pub(crate) fn trace(
    surface: &Surface,
    candidates: &[(u32, u8)],
    crossing: impl Fn(u32, u32) -> DVec3,
    scratch: &mut Scratch,
) -> Vec<Vec<EdgePoint>> {
    let Scratch {
        edge_points,
        points,
        links,
        segments,
        visited,
        starts,
        cycles,
        walks,
        walk_start,
        at,
        which,
        votes,
    } = scratch;
    points.clear();
    links.clear();
    segments.clear();
    // A triangle puts a point on two of its edges.
    edge_points.begin(2 * candidates.len());

    // The point on the edge from `a` (inside when `a_in`) to `b`, on the other side.
    let mut point_on =
        |a: u32, a_in: bool, b: u32, points: &mut Vec<EdgePoint>, links: &mut Vec<[u32; 2]>| {
            edge_points.get_or(a, b, || {
                let (out, inn) = if a_in { (b, a) } else { (a, b) };
                points.push(EdgePoint {
                    out,
                    inn,
                    pos: crossing(out, inn),
                });
                links.push([u32::MAX; 2]);
                points.len() as u32 - 1
            })
        };

    for &(t, mask) in candidates {
        let count = mask.count_ones();
        if count == 0 || count == 3 {
            continue;
        }
        let v = surface.triangles[t as usize];
        let ins = [mask & 1 != 0, mask & 2 != 0, mask & 4 != 0];
        // The odd vertex out: the one inside if only one is, else the one outside (the lowest
        // bit of a mask with it alone, chosen without a branch: which it is is as good as
        // random).
        let odd = if count == 1 { mask } else { !mask & 7 };
        let i = odd.trailing_zeros() as usize;
        let next = point_on(v[i], ins[i], v[(i + 1) % 3], points, links);
        let prev = point_on(v[(i + 2) % 3], ins[(i + 2) % 3], v[i], points, links);
        if next == prev {
            continue;
        }
        // Inside on the left: leave a lone inside corner toward its preceding edge, enter a
        // lone outside corner from it.
        let (p, q) = if count == 1 {
            (next, prev)
        } else {
            (prev, next)
        };
        segments.push((p, q));
        for (x, y) in [(p, q), (q, p)] {
            // The first free link, found without a branch on which it is (a third segment at a
            // point, only where the mesh is not manifold, is dropped).
            let l = &mut links[x as usize];
            let k = (l[0] != u32::MAX) as usize;
            if l[k] == u32::MAX {
                l[k] = y;
            }
        }
    }

    // Walk the links: open chains (only where a contour meets a mesh border, which a filled
    // patch does not have) from their ends first, then the cycles.
    let n = points.len();
    visited.clear();
    visited.resize(n, false);
    let degree = |p: usize| links[p].iter().filter(|&&x| x != u32::MAX).count();
    starts.clear();
    cycles.clear();
    for p in 0..n {
        match degree(p) {
            1 => starts.push(p),
            2 => cycles.push(p),
            _ => {}
        }
    }
    starts.append(cycles);
    walks.clear();
    walk_start.clear();
    walk_start.push(0);
    for &s in starts.iter() {
        if visited[s] {
            continue;
        }
        let (mut prev, mut cur) = (u32::MAX, s as u32);
        loop {
            visited[cur as usize] = true;
            walks.push(cur);
            let [a, b] = links[cur as usize];
            let next = if a != u32::MAX && a != prev && !visited[a as usize] {
                a
            } else if b != u32::MAX && b != prev && !visited[b as usize] {
                b
            } else {
                break;
            };
            prev = cur;
            cur = next;
        }
        walk_start.push(walks.len());
    }
    let loops = walk_start.len() - 1;
    let walk = |l: usize| &walks[walk_start[l]..walk_start[l + 1]];

    // Orient each loop by the majority of its segments' own directions.
    at.clear();
    at.resize(n, u32::MAX);
    which.clear();
    which.resize(n, u32::MAX);
    for li in 0..loops {
        for (k, &p) in walk(li).iter().enumerate() {
            at[p as usize] = k as u32;
            which[p as usize] = li as u32;
        }
    }
    votes.clear();
    votes.resize(loops, 0);
    for &(p, q) in segments.iter() {
        let li = which[p as usize];
        if li == u32::MAX || li != which[q as usize] {
            continue;
        }
        let len = walk(li as usize).len() as u32;
        let (kp, kq) = (at[p as usize], at[q as usize]);
        if (kp + 1) % len == kq {
            votes[li as usize] += 1;
        } else if (kq + 1) % len == kp {
            votes[li as usize] -= 1;
        }
    }
    (0..loops)
        .map(|li| {
            let mut l: Vec<EdgePoint> = walk(li).iter().map(|&p| points[p as usize]).collect();
            if votes[li] < 0 {
                l.reverse();
            }
            l
        })
        .collect()
}

/// The length of a closed polyline.
pub(crate) fn loop_length(points: &[DVec3]) -> f64 {
    closed_length(points, |p| *p)
}

/// The length of a contour: what [`loop_length`] gives for its points' positions, without a
/// list of them.
pub(crate) fn contour_length(points: &[EdgePoint]) -> f64 {
    closed_length(points, |p| p.pos)
}

/// The length of the closed polyline through `pos` of each of `points`: the segments summed in
/// order, the closing one last (no division per point to wrap round).
fn closed_length<T>(points: &[T], pos: impl Fn(&T) -> DVec3) -> f64 {
    let segment = |a: &T, b: &T| pos(a).distance(pos(b));
    let closing = points.last().zip(points.first());
    points
        .windows(2)
        .map(|w| segment(&w[0], &w[1]))
        .chain(closing.map(|(a, b)| segment(a, b)))
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_edge_keeps_its_point_within_a_call_and_forgets_it_after() {
        let mut table = EdgePoints::default();
        for (call, room) in [(0u32, 0usize), (1, 5), (2, 3000), (3, 10)] {
            table.begin(room);
            let mut made = 0u32;
            let mut new = || {
                made += 1;
                made - 1
            };
            // `room` edges of a strip, each asked for both ways round.
            let edges: Vec<(u32, u32)> = (0..room as u32)
                .map(|i| (i / 2, i / 2 + 1 + i % 2))
                .collect();
            for &(a, b) in &edges {
                let p = table.get_or(a, b, &mut new);
                assert_eq!(
                    table.get_or(b, a, || unreachable!("call {call}: {b}-{a}")),
                    p
                );
            }
            assert_eq!(made as usize, room, "call {call}: one point per edge");
        }
    }

    #[test]
    fn loop_lengths_are_the_sums_in_order() {
        let points: Vec<DVec3> = (0..7)
            .map(|i| {
                DVec3::new(
                    (i as f64 * 0.7).cos(),
                    (i as f64 * 1.3).sin(),
                    i as f64 / 7.0,
                )
            })
            .collect();
        for n in 0..points.len() {
            let p = &points[..n];
            let naive: f64 = (0..n).map(|i| p[i].distance(p[(i + 1) % n])).sum();
            assert_eq!(loop_length(p).to_bits(), naive.to_bits(), "{n} points");
            let contour: Vec<EdgePoint> = p
                .iter()
                .map(|&pos| EdgePoint {
                    out: 0,
                    inn: 0,
                    pos,
                })
                .collect();
            assert_eq!(contour_length(&contour).to_bits(), naive.to_bits());
        }
    }
}
