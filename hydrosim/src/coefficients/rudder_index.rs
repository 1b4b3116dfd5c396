//! The sets of a coefficient file indexed by rudder angle, axis and direction: the measured
//! angles sorted once, so that finding a set's neighbours is a binary search rather than
//! scans of every set (the simulator looks up three sets per derivative evaluation).
//! [`CoefficientFile::set_at`] and [`CoefficientFile::damping`] go through it;
//! [`IndexedFile`] keeps one with its file for the simulator.

use super::{CoefficientError, CoefficientFile, DampingSet, MIRROR, RANGE_EDGE_DEG};
use crate::frame::{Direction, VelocityAxis};

impl CoefficientFile {
    /// The set at any rudder angle `rudder_deg` (degrees, the unit the file keys its sets
    /// by): linear interpolation between neighbouring measured angles; mirror symmetry for
    /// an angle whose opposite is in the measured range (or within [`RANGE_EDGE_DEG`] of
    /// it). An angle within [`RANGE_EDGE_DEG`] outside the measured range that the mirror
    /// does not cover is taken at the range's end.
    pub fn set_at(
        &self,
        rudder_deg: f64,
        axis: VelocityAxis,
        dir: Direction,
    ) -> Result<DampingSet, CoefficientError> {
        RudderIndex::new(self).set_at(self, rudder_deg, axis, dir)
    }

    /// Damping force `[X Y Z K M N]` (N, N m) at body velocity `nu = [u v w p q r]` (m/s,
    /// rad/s) relative to the water and rudder angle `rudder` (rad): translational sets by
    /// superposition over u, v, w with direction switching, plus the rotational terms. (The
    /// sets are keyed by the file's degrees; [`CoefficientFile::set_at`] takes those.)
    pub fn damping(&self, nu: [f64; 6], rudder: f64) -> Result<[f64; 6], CoefficientError> {
        RudderIndex::new(self).damping(self, nu, rudder)
    }
}

/// The measured rudder angles of a file (degrees, ascending, distinct) and, per axis and
/// direction, the first set at each of them.
#[derive(Debug, Clone, PartialEq)]
pub struct RudderIndex {
    angles: Vec<f64>,
    /// `slots[axis][direction][k]`: index in `sets` of the first set at `angles[k]`.
    slots: [[Vec<Option<usize>>; 2]; 3],
}

fn direction_index(d: Direction) -> usize {
    match d {
        Direction::Positive => 0,
        Direction::Negative => 1,
    }
}

impl RudderIndex {
    /// The index of `file`'s sets.
    pub fn new(file: &CoefficientFile) -> Self {
        let mut angles: Vec<f64> = file.sets.iter().map(|s| s.set.rudder_deg).collect();
        angles.sort_by(f64::total_cmp);
        angles.dedup();
        let mut slots: [[Vec<Option<usize>>; 2]; 3] =
            std::array::from_fn(|_| std::array::from_fn(|_| vec![None; angles.len()]));
        for (i, s) in file.sets.iter().enumerate() {
            let Some(k) = angles.iter().position(|a| *a == s.set.rudder_deg) else {
                continue;
            };
            let slot = &mut slots[s.set.axis.index()][direction_index(s.set.direction)][k];
            if slot.is_none() {
                *slot = Some(i);
            }
        }
        RudderIndex { angles, slots }
    }

    /// The set at the measured angle `angles[k]`.
    fn exact<'a>(
        &self,
        file: &'a CoefficientFile,
        k: usize,
        axis: VelocityAxis,
        dir: Direction,
    ) -> Option<&'a DampingSet> {
        let i = (*self.slots[axis.index()][direction_index(dir)].get(k)?)?;
        Some(&file.sets[i].set)
    }

    /// [`CoefficientFile::set_at`] of `file` (which this index must have been built from).
    pub fn set_at(
        &self,
        file: &CoefficientFile,
        rudder_deg: f64,
        axis: VelocityAxis,
        dir: Direction,
    ) -> Result<DampingSet, CoefficientError> {
        let missing = CoefficientError::Missing {
            rudder_deg,
            axis,
            direction: dir,
        };
        let (Some(&lo), Some(&hi)) = (self.angles.first(), self.angles.last()) else {
            return Err(missing);
        };
        let within = |d: f64, tol: f64| d >= lo - tol && d <= hi + tol;
        let inside = |d: f64| within(d, 1e-12);
        if !inside(rudder_deg) && within(-rudder_deg, RANGE_EDGE_DEG) {
            return self.mirrored(file, rudder_deg, axis, dir, inside(0.0));
        }
        if !within(rudder_deg, RANGE_EDGE_DEG) {
            return Err(missing);
        }
        let at = rudder_deg.clamp(lo, hi);
        // k1: the smallest angle >= at - 1e-12 (one exists: at <= hi); k1 - 1 the largest
        // below it.
        let k1 = self.angles.partition_point(|a| *a < at - 1e-12);
        let a1 = self.angles[k1];
        if (a1 - at).abs() <= 1e-12 || k1 == 0 {
            return self.exact(file, k1, axis, dir).cloned().ok_or(missing);
        }
        let a0 = self.angles[k1 - 1];
        let (s0, s1) = match (
            self.exact(file, k1 - 1, axis, dir),
            self.exact(file, k1, axis, dir),
        ) {
            (Some(a), Some(b)) => (a, b),
            _ => return Err(missing),
        };
        let w = (at - a0) / (a1 - a0);
        Ok(DampingSet {
            rudder_deg,
            axis,
            direction: dir,
            linear: std::array::from_fn(|i| (1.0 - w) * s0.linear[i] + w * s1.linear[i]),
            quadratic: std::array::from_fn(|i| (1.0 - w) * s0.quadratic[i] + w * s1.quadratic[i]),
        })
    }

    /// The set at `rudder_deg`, outside the measured range, from the measured set at
    /// `-rudder_deg` by the x-z symmetry `tau(delta, nu) = S tau(-delta, S nu)` (`nu_j` flips
    /// with `S_j`). When rudder 0 is in the measured range (`zero_measured`), only the
    /// rudder's increment over the set at 0 is mirrored and the set at 0 is kept as measured:
    /// a measured set at 0 is never exactly symmetric (noise, a misaligned model), and
    /// mirroring it whole would make the force jump where the rudder crosses 0, which an
    /// autopilot holding a heading does all the time.
    fn mirrored(
        &self,
        file: &CoefficientFile,
        rudder_deg: f64,
        axis: VelocityAxis,
        dir: Direction,
        zero_measured: bool,
    ) -> Result<DampingSet, CoefficientError> {
        let m_j = MIRROR[axis.index()];
        let d2 = if m_j < 0.0 { dir.opposite() } else { dir };
        let s = self.set_at(file, -rudder_deg, axis, d2)?;
        let sign: [f64; 6] = std::array::from_fn(|i| MIRROR[i] * m_j);
        let (linear, quadratic) = if zero_measured {
            let (z, zm) = (
                self.set_at(file, 0.0, axis, dir)?,
                self.set_at(file, 0.0, axis, d2)?,
            );
            (
                std::array::from_fn(|i| z.linear[i] + sign[i] * (s.linear[i] - zm.linear[i])),
                std::array::from_fn(|i| {
                    z.quadratic[i] + sign[i] * (s.quadratic[i] - zm.quadratic[i])
                }),
            )
        } else {
            (
                std::array::from_fn(|i| sign[i] * s.linear[i]),
                std::array::from_fn(|i| sign[i] * s.quadratic[i]),
            )
        };
        Ok(DampingSet {
            rudder_deg,
            axis,
            direction: dir,
            linear,
            quadratic,
        })
    }

    /// [`CoefficientFile::damping`] of `file` (which this index must have been built from).
    pub fn damping(
        &self,
        file: &CoefficientFile,
        nu: [f64; 6],
        rudder: f64,
    ) -> Result<[f64; 6], CoefficientError> {
        let rudder_deg = rudder.to_degrees();
        let mut tau = [0.0; 6];
        for axis in VelocityAxis::ALL {
            let v = nu[axis.index()];
            if v == 0.0 {
                continue;
            }
            let f = self
                .set_at(file, rudder_deg, axis, Direction::of(v))?
                .force(v);
            for i in 0..6 {
                tau[i] += f[i];
            }
        }
        for k in 0..3 {
            let w = nu[3 + k];
            tau[3 + k] +=
                file.rotational.linear[k] * w + file.rotational.quadratic[k] * w * w.abs();
        }
        Ok(tau)
    }
}

/// A coefficient file with the index of its sets, built once (the file cannot be changed
/// behind the index's back: it is only lent out).
#[derive(Debug, Clone, PartialEq)]
pub struct IndexedFile {
    file: CoefficientFile,
    index: RudderIndex,
}

impl IndexedFile {
    /// `file` and its index.
    pub fn new(file: CoefficientFile) -> Self {
        let index = RudderIndex::new(&file);
        IndexedFile { file, index }
    }

    /// The file.
    pub fn file(&self) -> &CoefficientFile {
        &self.file
    }

    /// [`CoefficientFile::damping`], through the index.
    pub fn damping(&self, nu: [f64; 6], rudder: f64) -> Result<[f64; 6], CoefficientError> {
        self.index.damping(&self.file, nu, rudder)
    }
}

impl std::ops::Deref for IndexedFile {
    type Target = CoefficientFile;

    fn deref(&self) -> &CoefficientFile {
        &self.file
    }
}
