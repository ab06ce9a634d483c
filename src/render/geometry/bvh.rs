//! A bounding-volume hierarchy over a mesh's triangles.

use glam::DVec3;

#[derive(Debug, Clone, Copy)]
pub(super) struct Node {
    pub(super) lo: DVec3,
    pub(super) hi: DVec3,
    /// Leaf: first index into `order` and count > 0; inner: children at
    /// `start`, `start + 1`, count 0.
    pub(super) start: u32,
    pub(super) count: u32,
}

impl Node {
    #[inline]
    pub(super) fn slab(&self, o: DVec3, inv: DVec3, t_min: f64, t_max: f64) -> bool {
        let t0 = (self.lo - o) * inv;
        let t1 = (self.hi - o) * inv;
        let near = t0.min(t1).max_element().max(t_min);
        let far = t0.max(t1).min_element().min(t_max);
        near <= far
    }
}

/// A bounding-volume hierarchy over a mesh's triangles: median split on
/// the widest axis of the centroids, leaves of ≤ 4 triangles.
#[derive(Debug, Clone, Default)]
pub(super) struct Bvh {
    pub(super) nodes: Vec<Node>,
    pub(super) order: Vec<u32>,
    /// Per entry of `order`: the triangle's first vertex and its two edges,
    /// stored in leaf order so a leaf's tests read memory in sequence.
    pub(super) edges: Vec<[DVec3; 3]>,
}

impl Bvh {
    pub(super) fn build(positions: &[DVec3], triangles: &[[u32; 3]]) -> Bvh {
        let mut order: Vec<u32> = (0..triangles.len() as u32).collect();
        let bounds = |t: &[u32; 3]| {
            let p = t.map(|v| positions[v as usize]);
            (p[0].min(p[1]).min(p[2]), p[0].max(p[1]).max(p[2]))
        };
        let centroid = |t: &[u32; 3]| {
            let (lo, hi) = bounds(t);
            (lo + hi) * 0.5
        };
        let mut nodes = vec![Node {
            lo: DVec3::ZERO,
            hi: DVec3::ZERO,
            start: 0,
            count: triangles.len() as u32,
        }];
        // (node index, range in `order`)
        let mut work = vec![(0usize, 0usize, triangles.len())];
        while let Some((ni, start, end)) = work.pop() {
            let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
            let (mut clo, mut chi) = (lo, hi);
            for &ti in &order[start..end] {
                let (a, b) = bounds(&triangles[ti as usize]);
                lo = lo.min(a);
                hi = hi.max(b);
                let c = centroid(&triangles[ti as usize]);
                clo = clo.min(c);
                chi = chi.max(c);
            }
            nodes[ni].lo = lo;
            nodes[ni].hi = hi;
            // Depth stays ≤ 64 (the traversal stack): log2 of any mesh
            // this renderer takes is far below that.
            if end - start <= 4 {
                nodes[ni].start = start as u32;
                nodes[ni].count = (end - start) as u32;
                continue;
            }
            let ext = chi - clo;
            let axis = if ext.x >= ext.y && ext.x >= ext.z {
                0
            } else if ext.y >= ext.z {
                1
            } else {
                2
            };
            let mid = (start + end) / 2;
            order[start..end].select_nth_unstable_by(mid - start, |&a, &b| {
                centroid(&triangles[a as usize])[axis]
                    .total_cmp(&centroid(&triangles[b as usize])[axis])
            });
            let left = nodes.len();
            let empty = Node {
                lo: DVec3::ZERO,
                hi: DVec3::ZERO,
                start: 0,
                count: 0,
            };
            nodes.push(empty);
            nodes.push(empty);
            nodes[ni].start = left as u32;
            nodes[ni].count = 0;
            work.push((left, start, mid));
            work.push((left + 1, mid, end));
        }
        if triangles.is_empty() {
            nodes[0].lo = DVec3::splat(f64::INFINITY);
            nodes[0].hi = DVec3::splat(f64::NEG_INFINITY);
        }
        let edges = order
            .iter()
            .map(|&ti| {
                let [a, b, c] = triangles[ti as usize].map(|v| positions[v as usize]);
                [a, b - a, c - a]
            })
            .collect();
        Bvh {
            nodes,
            order,
            edges,
        }
    }
}
