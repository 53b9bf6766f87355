//! Object masks from a label image: connected components and the minimum pixel count.

/// The 4-neighbours of pixel `p` (row-major, `width` × `height`) inside the image.
pub(crate) fn neighbours4(p: usize, width: usize, height: usize) -> impl Iterator<Item = usize> {
    let (u, v) = (p % width, p / width);
    [
        (u > 0).then(|| p - 1),
        (u + 1 < width).then(|| p + 1),
        (v > 0).then(|| p - width),
        (v + 1 < height).then(|| p + width),
    ]
    .into_iter()
    .flatten()
}

/// The largest 4-connected component of `mask` (row-major, `width` wide) and its pixel count;
/// `None` when the mask is empty.
pub fn largest_component(mask: &[bool], width: usize) -> Option<(Vec<bool>, usize)> {
    let height = mask.len() / width.max(1);
    let mut component = vec![u32::MAX; mask.len()];
    let mut best: Option<(u32, usize)> = None;
    let mut stack = Vec::new();
    let mut next = 0u32;
    for start in 0..mask.len() {
        if !mask[start] || component[start] != u32::MAX {
            continue;
        }
        let mut size = 0;
        component[start] = next;
        stack.push(start);
        while let Some(p) = stack.pop() {
            size += 1;
            for q in neighbours4(p, width, height) {
                if mask[q] && component[q] == u32::MAX {
                    component[q] = next;
                    stack.push(q);
                }
            }
        }
        if best.is_none_or(|(_, s)| size > s) {
            best = Some((next, size));
        }
        next += 1;
    }
    best.map(|(id, size)| (component.iter().map(|&c| c == id).collect(), size))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keeps_the_largest_four_connected_blob() {
        // Row-major 5×3: a 3-pixel L on the left, a 4-pixel block on the right, a diagonal
        // neighbour that 4-connectivity keeps apart.
        let m = [
            1, 1, 0, 1, 1, //
            1, 0, 0, 1, 1, //
            0, 1, 0, 0, 0,
        ];
        let mask: Vec<bool> = m.iter().map(|&x| x == 1).collect();
        let (largest, size) = largest_component(&mask, 5).unwrap();
        assert_eq!(size, 4);
        let expected: Vec<bool> = [0, 0, 0, 1, 1, 0, 0, 0, 1, 1, 0, 0, 0, 0, 0]
            .iter()
            .map(|&x| x == 1)
            .collect();
        assert_eq!(largest, expected);
        assert_eq!(largest_component(&[false; 6], 3), None);
    }
}
