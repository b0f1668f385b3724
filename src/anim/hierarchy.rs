//! Parent chains: which object's pose is relative to which, and the world poses they give.

use super::Rbt;

/// The parent links of a set of objects (indices into one list), checked to be acyclic,
/// with an evaluation order in which every parent comes before its children.
///
/// World poses follow `world_i = world_{parent(i)} ∘ local_i` (an object without a parent
/// has `world_i = local_i`); each local pose is evaluated once per time.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Hierarchy {
    parents: Vec<Option<usize>>,
    /// Every index once, parents before children.
    order: Vec<usize>,
}

/// Why parent links do not form a hierarchy.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum HierarchyError {
    /// Object `object` names a parent index outside the list.
    #[error("object {object}: parent {parent} is not another object of the list")]
    NoSuchParent {
        /// The object with the bad link.
        object: usize,
        /// The index it names.
        parent: usize,
    },
    /// The parents form a loop: `cycle[0]`'s parent is `cycle[1]`, … and the last is
    /// `cycle[0]` again.
    #[error("parents form a loop through objects {cycle:?}")]
    Loop {
        /// The indices along the loop, first repeated at the end.
        cycle: Vec<usize>,
    },
}

impl Hierarchy {
    /// Checks the links (`parents[i]` is object `i`'s parent) and orders them, walking each
    /// chain once (depth-first: `O(n)`).
    pub fn new(parents: Vec<Option<usize>>) -> Result<Self, HierarchyError> {
        let n = parents.len();
        for (object, p) in parents.iter().enumerate() {
            if let Some(parent) = *p {
                if parent >= n {
                    return Err(HierarchyError::NoSuchParent { object, parent });
                }
            }
        }
        // 0 = not visited, 1 = on the current chain, 2 = placed.
        let mut state = vec![0u8; n];
        let mut order = Vec::with_capacity(n);
        let mut chain: Vec<usize> = Vec::new();
        for i in 0..n {
            let mut j = i;
            chain.clear();
            loop {
                match state[j] {
                    2 => break,
                    1 => {
                        let start = chain.iter().position(|&k| k == j).unwrap_or(0);
                        let mut cycle = chain[start..].to_vec();
                        cycle.push(j);
                        return Err(HierarchyError::Loop { cycle });
                    }
                    _ => {
                        state[j] = 1;
                        chain.push(j);
                        match parents[j] {
                            Some(p) => j = p,
                            None => break,
                        }
                    }
                }
            }
            for &k in chain.iter().rev() {
                state[k] = 2;
                order.push(k);
            }
        }
        Ok(Hierarchy { parents, order })
    }

    /// The number of objects.
    #[must_use]
    pub fn len(&self) -> usize {
        self.parents.len()
    }

    /// True when there are no objects.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.parents.is_empty()
    }

    /// Object `i`'s parent, if any.
    #[must_use]
    pub fn parent(&self, i: usize) -> Option<usize> {
        self.parents.get(i).copied().flatten()
    }

    /// World poses of every object into `out` (cleared first, index order):
    /// `world_i = world_{parent(i)} ∘ local(i)`, with `local(i)` called once per object.
    pub fn world_poses(&self, mut local: impl FnMut(usize) -> Rbt, out: &mut Vec<Rbt>) {
        out.clear();
        out.resize(self.parents.len(), Rbt::IDENTITY);
        for &i in &self.order {
            let l = local(i);
            out[i] = match self.parents[i] {
                Some(p) => out[p].compose(&l),
                None => l,
            };
        }
    }
}

#[cfg(test)]
mod tests {
    use glam::{DQuat, DVec3};

    use super::*;

    #[test]
    fn parents_come_first_and_loops_are_refused() {
        // 0 ← 2 ← 1 (1's parent is 2, 2's parent is 0), 3 alone.
        let h = Hierarchy::new(vec![None, Some(2), Some(0), None]).unwrap();
        let pos = |i: usize| h.order.iter().position(|&k| k == i).unwrap();
        assert!(pos(0) < pos(2) && pos(2) < pos(1), "{:?}", h.order);
        assert_eq!(h.order.len(), 4);
        let e = Hierarchy::new(vec![Some(1), Some(2), Some(1)]).unwrap_err();
        assert_eq!(
            e,
            HierarchyError::Loop {
                cycle: vec![1, 2, 1]
            }
        );
        assert!(matches!(
            Hierarchy::new(vec![Some(5)]),
            Err(HierarchyError::NoSuchParent {
                object: 0,
                parent: 5
            })
        ));
        assert_eq!(
            Hierarchy::new(vec![Some(0)]),
            Err(HierarchyError::Loop { cycle: vec![0, 0] })
        );
    }

    #[test]
    fn world_is_parent_then_local() {
        // A child 1 unit along the parent's x; the parent turned 90° about z and moved.
        let h = Hierarchy::new(vec![Some(1), None]).unwrap();
        let parent = Rbt {
            t: DVec3::new(0.0, 0.0, 5.0),
            r: DQuat::from_rotation_z(std::f64::consts::FRAC_PI_2),
        };
        let child = Rbt {
            t: DVec3::X,
            r: DQuat::IDENTITY,
        };
        let mut calls = 0;
        let mut out = Vec::new();
        h.world_poses(
            |i| {
                calls += 1;
                if i == 1 {
                    parent
                } else {
                    child
                }
            },
            &mut out,
        );
        assert_eq!(calls, 2);
        // The child's origin: t_p + r_p·(1, 0, 0) = (0, 1, 5).
        assert!(
            (out[0].t - DVec3::new(0.0, 1.0, 5.0)).length() < 1e-12,
            "{}",
            out[0].t
        );
        assert_eq!(out[1], parent);
    }
}
