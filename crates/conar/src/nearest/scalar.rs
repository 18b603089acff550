//! The scalar searches, and the band and candidate helpers that the vector search shares.

/// Squares above `least · (1 + 1e-14)` have roots above sqrt(least) even after rounding (two
/// roots that round together differ by about 2⁻⁵³ relatively, so their squares by 2⁻⁵²); the
/// absolute term keeps the band wide enough among subnormal squares, whose precision is
/// coarser. A wider band only costs a root per extra candidate.
#[inline]
pub(crate) fn rounding_band(least: f64) -> f64 {
    least * (1.0 + 1e-14) + f64::MIN_POSITIVE
}

/// Eq. (2) / (8): the first of the nearest neurons of a column and its distance, as
/// [`first_nearest_reference`] finds them over every neuron.
pub(crate) fn first_nearest_of_all(squares: &[f64]) -> Option<(usize, f64)> {
    // Every neuron is a member: the mask is all zeros.
    const EVERY_ONE: [f64; 64] = [0.0; 64];
    if has_nan(squares) || squares.len() > EVERY_ONE.len() {
        return first_nearest_reference(squares, |_| true);
    }
    match <&[f64; 12]>::try_from(squares) {
        // The thesis's columns: loops of known length, unrolled.
        Ok(twelve) => {
            let every = &EVERY_ONE[..12];
            first_in_group_at(twelve, every, least_in_group(twelve, every))
        }
        Err(_) => {
            let every = &EVERY_ONE[..squares.len()];
            first_in_group_at(squares, every, least_in_group(squares, every))
        }
    }
}

/// A group of neurons (the proud ones, or the others) as an additive mask: 0 for a member,
/// +∞ for a neuron outside. s + 0 is s (squares are never −0) and s + ∞ is ∞, so the searches
/// over a group are plain minima and comparisons, which compile without branches.
pub(crate) fn group_mask(members: &[bool], member: bool, out: &mut Vec<f64>) {
    out.clear();
    out.extend(
        members
            .iter()
            .map(|&m| if m == member { 0.0 } else { f64::INFINITY }),
    );
}

/// The least of `squares[j] + mask[j]`: the least square in the group (+∞ when empty). NaN
/// squares are passed over (the callers have checked there are none).
#[inline(always)]
pub(crate) fn least_in_group(squares: &[f64], mask: &[f64]) -> f64 {
    let mut lanes = [f64::INFINITY; 4];
    let mut pairs = squares.chunks_exact(4).zip(mask.chunks_exact(4));
    for (s, m) in pairs.by_ref() {
        for i in 0..4 {
            let v = s[i] + m[i];
            lanes[i] = if v < lanes[i] { v } else { lanes[i] };
        }
    }
    let done = squares.len() / 4 * 4;
    for (i, (&s, &m)) in squares[done..].iter().zip(&mask[done..]).enumerate() {
        let v = s + m;
        lanes[i] = if v < lanes[i] { v } else { lanes[i] };
    }
    let (a, b) = (lanes[0].min(lanes[1]), lanes[2].min(lanes[3]));
    a.min(b)
}

/// The first member of the group (given by its mask) whose distance is sqrt(`least`), with that
/// distance; `least` is the least square in the group. `None` only when the group is empty.
#[inline(always)]
pub(crate) fn first_in_group_at(squares: &[f64], mask: &[f64], least: f64) -> Option<(usize, f64)> {
    if least == f64::INFINITY {
        return first_member(mask);
    }
    let band = rounding_band(least);
    if squares.len() > 64 {
        let distance = least.sqrt();
        return squares
            .iter()
            .zip(mask)
            .position(|(&s, &m)| s + m <= band && s.sqrt() == distance)
            .map(|j| (j, distance));
    }
    // With `band` finite, s + m ≤ band says "a member within the band".
    let candidates = squares
        .iter()
        .zip(mask)
        .enumerate()
        .fold(0u64, |set, (j, (&s, &m))| {
            set | (u64::from(s + m <= band) << j)
        });
    first_candidate_at(squares, candidates, least)
}

/// Every member at +∞ (or no member): the first member, as in the scan.
#[inline(always)]
pub(crate) fn first_member(mask: &[f64]) -> Option<(usize, f64)> {
    mask.iter()
        .position(|&m| m == 0.0)
        .map(|j| (j, f64::INFINITY))
}

/// The first of the `candidates` (a bit set of neurons, those within the band of `least`)
/// whose distance is sqrt(`least`), with that distance.
#[inline(always)]
pub(crate) fn first_candidate_at(
    squares: &[f64],
    mut candidates: u64,
    least: f64,
) -> Option<(usize, f64)> {
    let distance = least.sqrt();
    // Almost always the first candidate is the least square itself.
    while candidates != 0 {
        let j = candidates.trailing_zeros() as usize;
        let s = squares[j];
        if s == least || s.sqrt() == distance {
            return Some((j, distance));
        }
        candidates &= candidates - 1;
    }
    None
}

/// Eq. (17) (acceptance Θ) and eq. (18) (acceptance O): the nearest proud neuron whose distance
/// is below `acceptance`, or else the nearest neuron that is not proud; as
/// [`proud_or_free_reference`] decides. `proud_mask` and `free_mask` are [`group_mask`]s of
/// `proud`.
pub(crate) fn proud_or_free(
    squares: &[f64],
    proud: &[bool],
    [proud_mask, free_mask]: [&[f64]; 2],
    acceptance: f64,
) -> Option<(usize, f64)> {
    match (
        <&[f64; 12]>::try_from(squares),
        <&[f64; 12]>::try_from(proud_mask),
        <&[f64; 12]>::try_from(free_mask),
    ) {
        // The thesis's columns: loops of known length, unrolled.
        (Ok(s), Ok(p), Ok(f)) => proud_or_free_masked(s, proud, [p, f], acceptance),
        _ => proud_or_free_masked(squares, proud, [proud_mask, free_mask], acceptance),
    }
}

#[inline(always)]
pub(crate) fn proud_or_free_masked(
    squares: &[f64],
    proud: &[bool],
    [proud_mask, free_mask]: [&[f64]; 2],
    acceptance: f64,
) -> Option<(usize, f64)> {
    if has_nan(squares) {
        return proud_or_free_reference(squares, proud, acceptance);
    }
    let least_proud = least_in_group(squares, proud_mask);
    // The nearest proud neuron's distance is below Θ exactly when some proud neuron's is.
    if root_below(least_proud, acceptance) {
        return first_in_group_at(squares, proud_mask, least_proud);
    }
    first_in_group_at(squares, free_mask, least_in_group(squares, free_mask))
}

/// `sqrt(square) < bound`, mostly without the root: a square clearly below or above the
/// bound's square decides it (the relative band of 1e-14 is far wider than the rounding of the
/// root and of the bound's square); only near the boundary is the root taken.
#[inline]
pub(crate) fn root_below(square: f64, bound: f64) -> bool {
    if bound.is_nan() || bound <= 0.0 {
        // A root is ≥ 0, never below 0 or below NaN.
        return false;
    }
    let bound_sq = bound * bound;
    if bound_sq.is_finite() && bound_sq > 1e-290 {
        if square < bound_sq * (1.0 - 1e-14) {
            return true;
        }
        if square > bound_sq * (1.0 + 1e-14) {
            return false;
        }
    }
    square.sqrt() < bound
}

/// Whether any square is NaN (only NaN inputs make one): then the searches take the
/// reference path, whose `total_cmp` order places NaN.
#[inline(always)]
pub(crate) fn has_nan(squares: &[f64]) -> bool {
    squares.iter().fold(false, |nan, s| nan | s.is_nan())
}

/// The definition: the distances' first minimum in index order under `total_cmp`.
pub(crate) fn first_nearest_reference(
    squares: &[f64],
    allowed: impl Fn(usize) -> bool,
) -> Option<(usize, f64)> {
    let mut best: Option<(usize, f64)> = None;
    for (j, &s) in squares.iter().enumerate() {
        let d = s.sqrt();
        if allowed(j) && best.is_none_or(|(_, b)| d.total_cmp(&b).is_lt()) {
            best = Some((j, d));
        }
    }
    best
}

/// The definition of eq. (17): the two searches as written.
pub(crate) fn proud_or_free_reference(
    squares: &[f64],
    proud: &[bool],
    acceptance: f64,
) -> Option<(usize, f64)> {
    first_nearest_reference(squares, |j| proud[j] && squares[j].sqrt() < acceptance)
        .or_else(|| first_nearest_reference(squares, |j| !proud[j]))
}
