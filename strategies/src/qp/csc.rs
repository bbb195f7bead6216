//! Triplets to compressed sparse columns (sorted, duplicates summed), for OSQP.

/// `(indptr, indices, data)` of an `nrows × ncols` matrix. With `keep` set,
/// every listed `(row, col)` is stored even when its values sum to zero, so that
/// matrices built from the same pattern have the same structure.
pub(crate) fn from_triplets(
    ncols: usize,
    t: &[(usize, usize, f64)],
) -> (Vec<usize>, Vec<usize>, Vec<f64>) {
    let mut sorted: Vec<(usize, usize, f64)> = t.iter().map(|&(i, j, v)| (j, i, v)).collect();
    sorted.sort_by(|a, b| (a.0, a.1).cmp(&(b.0, b.1)));
    let mut indptr = vec![0usize; ncols + 1];
    let (mut indices, mut data): (Vec<usize>, Vec<f64>) = (vec![], vec![]);
    let mut last: Option<(usize, usize)> = None;
    for (j, i, v) in sorted {
        if last == Some((j, i)) {
            *data.last_mut().expect("an entry was pushed") += v;
            continue;
        }
        indices.push(i);
        data.push(v);
        indptr[j + 1] += 1;
        last = Some((j, i));
    }
    for j in 0..ncols {
        indptr[j + 1] += indptr[j];
    }
    (indptr, indices, data)
}

#[cfg(test)]
mod tests {
    #[test]
    fn sums_duplicates_in_column_order() {
        let (p, i, d) =
            super::from_triplets(2, &[(1, 1, 2.0), (0, 0, 1.0), (1, 1, 3.0), (0, 1, 4.0)]);
        assert_eq!(p, vec![0, 1, 3]);
        assert_eq!(i, vec![0, 0, 1]);
        assert_eq!(d, vec![1.0, 4.0, 5.0]);
    }
}
