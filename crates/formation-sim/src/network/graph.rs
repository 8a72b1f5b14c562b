//! Reachability over the directed communication graph.

use super::topology::Edge;

/// Out-neighbours (or in-neighbours if `reverse`) of every agent, compressed row storage.
fn adjacency(n: usize, links: &[Edge], reverse: bool) -> (Vec<usize>, Vec<usize>) {
    let mut offsets = vec![0usize; n + 1];
    let ends = |e: &Edge| {
        if reverse { (e.to, e.from) } else { (e.from, e.to) }
    };
    for e in links {
        let (a, b) = ends(e);
        if a < n && b < n {
            offsets[a + 1] += 1;
        }
    }
    for k in 0..n {
        offsets[k + 1] += offsets[k];
    }
    let mut next = offsets.clone();
    let mut targets = vec![0usize; offsets[n]];
    for e in links {
        let (a, b) = ends(e);
        if a < n && b < n {
            targets[next[a]] = b;
            next[a] += 1;
        }
    }
    (offsets, targets)
}

/// Agents reached from `sources` along the links (or against them if `reverse`).
fn reachable(n: usize, links: &[Edge], sources: &[usize], reverse: bool) -> Vec<bool> {
    let (offsets, targets) = adjacency(n, links, reverse);
    let mut seen = vec![false; n];
    let mut stack: Vec<usize> = sources.iter().copied().filter(|&s| s < n).collect();
    for &s in &stack {
        seen[s] = true;
    }
    while let Some(a) = stack.pop() {
        for &b in &targets[offsets[a]..offsets[a + 1]] {
            if !seen[b] {
                seen[b] = true;
                stack.push(b);
            }
        }
    }
    seen
}

/// Whether every agent has a directed path to every other (P0 Theorem 2 requires it);
/// links naming agents `>= n` are ignored.
pub fn is_strongly_connected(n: usize, links: &[Edge]) -> bool {
    n == 0
        || (reachable(n, links, &[0], false).iter().all(|&r| r) && reachable(n, links, &[0], true).iter().all(|&r| r))
}

/// `hears[i]`: whether agent `i` hears some agent of `targets` (a pinned or leader agent
/// `p`), that is, there is a directed path `p -> ... -> i`; each target hears itself.
pub fn reaches(n: usize, links: &[Edge], targets: &[usize]) -> Vec<bool> {
    reachable(n, links, targets, false)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn chain(n: usize) -> Vec<Edge> {
        (1..n).map(|i| Edge { from: i - 1, to: i, weight: 1.0 }).collect()
    }

    #[test]
    fn ring_is_strongly_connected() {
        let mut links = chain(5);
        links.push(Edge { from: 4, to: 0, weight: 1.0 });
        assert!(is_strongly_connected(5, &links));
    }

    #[test]
    fn chain_is_not_strongly_connected() {
        assert!(!is_strongly_connected(5, &chain(5)));
        let mut both = chain(5);
        both.extend(chain(5).into_iter().map(|e| Edge { from: e.to, to: e.from, weight: 1.0 }));
        assert!(is_strongly_connected(5, &both));
        assert!(is_strongly_connected(1, &[]));
        assert!(!is_strongly_connected(2, &[]));
    }

    #[test]
    fn reaches_follows_link_direction() {
        // 0 -> 1 -> 2 -> 3, 4 isolated
        let links = chain(4);
        assert_eq!(reaches(5, &links, &[1]), vec![false, true, true, true, false]);
        assert_eq!(reaches(5, &links, &[3, 4]), vec![false, false, false, true, true]);
        assert_eq!(reaches(5, &links, &[]), vec![false; 5]);
        assert_eq!(reaches(5, &links, &[9]), vec![false; 5]);
    }
}
