//! Who talks to whom: the directed communication graph and its weights `c_ij`.

use std::collections::HashMap;

use crate::ConfigError;
pub use crate::scenario::topology_config::{Edge, TopologyConfig};

impl TopologyConfig {
    /// The links of this topology over `n` agents, sorted by receiver then sender; error
    /// paths are relative to the topology section (`edges[2].to`, `matrix[1][1]`).
    pub fn links(&self, n: usize) -> Result<Vec<Edge>, ConfigError> {
        let mut links = match self {
            Self::Directed { edges } => directed_links(edges, n)?,
            Self::Adjacency { matrix } => adjacency_links(matrix, n)?,
            Self::Ring { weight, bidirectional } => {
                check_weight("weight", *weight)?;
                if n < 2 {
                    return Err(ConfigError::new("", format!("a ring needs at least 2 agents, the scenario has {n}")));
                }
                let mut links = Vec::with_capacity(2 * n);
                for i in 0..n {
                    links.push(Edge { from: (i + n - 1) % n, to: i, weight: *weight });
                    // with 2 agents both neighbours are the same link
                    if *bidirectional && n > 2 {
                        links.push(Edge { from: (i + 1) % n, to: i, weight: *weight });
                    }
                }
                links
            }
            Self::Complete { weight } => {
                check_weight("weight", *weight)?;
                let mut links = Vec::with_capacity(n * n.saturating_sub(1));
                for i in 0..n {
                    for j in (0..n).filter(|&j| j != i) {
                        links.push(Edge { from: j, to: i, weight: *weight });
                    }
                }
                links
            }
        };
        links.sort_by_key(|e| (e.to, e.from));
        Ok(links)
    }
}

impl TopologyConfig {
    /// How many links [`TopologyConfig::links`] gives over `n` agents, counted without
    /// building them (a complete graph of 20,000 drones has 4e8); an upper bound for an
    /// invalid topology, which `links` then refuses.
    pub fn link_count(&self, n: usize) -> usize {
        match self {
            Self::Directed { edges } => edges.len(),
            Self::Adjacency { matrix } => matrix.iter().flatten().filter(|c| **c != 0.0).count(),
            Self::Ring { bidirectional, .. } => {
                if *bidirectional && n > 2 {
                    2 * n
                } else {
                    n
                }
            }
            Self::Complete { .. } => n.saturating_mul(n.saturating_sub(1)),
        }
    }
}

/// "agent index 12 out of range: the scenario has 10 agents"
pub(crate) fn check_agent(path: String, index: usize, n: usize) -> Result<(), ConfigError> {
    if index < n {
        Ok(())
    } else {
        Err(ConfigError::new(
            path,
            format!(
                "agent index {index} out of range: the scenario has {n} agents (indices 0 to {})",
                n.saturating_sub(1)
            ),
        ))
    }
}

fn check_weight(path: &str, weight: f64) -> Result<(), ConfigError> {
    if weight.is_finite() && weight > 0.0 {
        Ok(())
    } else {
        Err(ConfigError::new(path, format!("a link weight c_ij must be finite and > 0, got {weight}")))
    }
}

fn directed_links(edges: &[Edge], n: usize) -> Result<Vec<Edge>, ConfigError> {
    let mut seen: HashMap<(usize, usize), usize> = HashMap::with_capacity(edges.len());
    for (k, e) in edges.iter().enumerate() {
        check_agent(format!("edges[{k}].from"), e.from, n)?;
        check_agent(format!("edges[{k}].to"), e.to, n)?;
        check_weight(&format!("edges[{k}].weight"), e.weight)?;
        if e.from == e.to {
            return Err(ConfigError::new(
                format!("edges[{k}]"),
                format!("self-loop {0} -> {0}: an agent does not send to itself; remove this edge", e.from),
            ));
        }
        if let Some(first) = seen.insert((e.from, e.to), k) {
            return Err(ConfigError::new(
                format!("edges[{k}]"),
                format!("duplicate link {} -> {} (already given as edges[{first}]): give each link once", e.from, e.to),
            ));
        }
    }
    Ok(edges.to_vec())
}

fn adjacency_links(matrix: &[Vec<f64>], n: usize) -> Result<Vec<Edge>, ConfigError> {
    if matrix.len() != n {
        return Err(ConfigError::new(
            "matrix",
            format!(
                "the matrix has {} rows but the scenario has {n} agents: give one row per receiving agent",
                matrix.len()
            ),
        ));
    }
    let mut links = Vec::new();
    for (i, row) in matrix.iter().enumerate() {
        if row.len() != n {
            return Err(ConfigError::new(
                format!("matrix[{i}]"),
                format!(
                    "row {i} has {} entries but the scenario has {n} agents: give one column per sending agent",
                    row.len()
                ),
            ));
        }
        for (j, &c) in row.iter().enumerate() {
            let path = format!("matrix[{i}][{j}]");
            if !c.is_finite() || c < 0.0 {
                return Err(ConfigError::new(path, format!("c_{i}{j} must be finite and >= 0 (0 = no link), got {c}")));
            }
            if i == j && c != 0.0 {
                return Err(ConfigError::new(
                    path,
                    format!("the diagonal must be 0 (an agent does not send to itself), got {c}"),
                ));
            }
            if c > 0.0 {
                links.push(Edge { from: j, to: i, weight: c });
            }
        }
    }
    Ok(links)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pairs(links: &[Edge]) -> Vec<(usize, usize)> {
        links.iter().map(|e| (e.from, e.to)).collect()
    }

    fn err_path(t: &TopologyConfig, n: usize) -> String {
        t.links(n).err().map(|e| e.path).unwrap_or_default()
    }

    #[test]
    fn adjacency_rows_are_receivers() {
        // c_10 = 3: agent 0 sends to agent 1
        let t = TopologyConfig::Adjacency { matrix: vec![vec![0.0, 0.0], vec![3.0, 0.0]] };
        assert_eq!(t.links(2), Ok(vec![Edge { from: 0, to: 1, weight: 3.0 }]));
    }

    #[test]
    fn adjacency_refuses_wrong_shape_diagonal_and_negative_entries() {
        let shape = TopologyConfig::Adjacency { matrix: vec![vec![0.0, 1.0]] };
        assert_eq!(err_path(&shape, 2), "matrix");
        let row = TopologyConfig::Adjacency { matrix: vec![vec![0.0, 1.0], vec![1.0]] };
        assert_eq!(err_path(&row, 2), "matrix[1]");
        let diag = TopologyConfig::Adjacency { matrix: vec![vec![0.0, 1.0], vec![1.0, 2.0]] };
        assert_eq!(err_path(&diag, 2), "matrix[1][1]");
        let neg = TopologyConfig::Adjacency { matrix: vec![vec![0.0, -1.0], vec![1.0, 0.0]] };
        assert_eq!(err_path(&neg, 2), "matrix[0][1]");
    }

    #[test]
    fn directed_links_are_sorted_by_receiver() {
        let t = TopologyConfig::Directed {
            edges: vec![
                Edge { from: 2, to: 0, weight: 1.0 },
                Edge { from: 0, to: 1, weight: 1.0 },
                Edge { from: 1, to: 0, weight: 1.0 },
            ],
        };
        assert_eq!(pairs(&t.links(3).expect("valid")), vec![(1, 0), (2, 0), (0, 1)]);
    }

    #[test]
    fn directed_refuses_out_of_range_self_loop_duplicate_and_bad_weight() {
        let e = |from, to, weight| Edge { from, to, weight };
        let t = TopologyConfig::Directed { edges: vec![e(0, 1, 1.0), e(1, 2, 1.0), e(2, 12, 1.0)] };
        let err = t.links(10).expect_err("out of range");
        assert_eq!(err.path, "edges[2].to");
        assert!(err.message.starts_with("agent index 12 out of range: the scenario has 10 agents"));
        let t = TopologyConfig::Directed { edges: vec![e(3, 3, 1.0)] };
        assert_eq!(err_path(&t, 10), "edges[0]");
        let t = TopologyConfig::Directed { edges: vec![e(0, 1, 1.0), e(0, 1, 2.0)] };
        assert_eq!(err_path(&t, 10), "edges[1]");
        let t = TopologyConfig::Directed { edges: vec![e(0, 1, 0.0)] };
        assert_eq!(err_path(&t, 10), "edges[0].weight");
        let t = TopologyConfig::Directed { edges: vec![e(0, 1, f64::NAN)] };
        assert_eq!(err_path(&t, 10), "edges[0].weight");
    }

    #[test]
    fn ring_wraps_around_and_can_be_bidirectional() {
        let one_way = TopologyConfig::Ring { weight: 1.0, bidirectional: false };
        assert_eq!(pairs(&one_way.links(3).expect("valid")), vec![(2, 0), (0, 1), (1, 2)]);
        let both = TopologyConfig::Ring { weight: 1.0, bidirectional: true };
        assert_eq!(both.links(4).expect("valid").len(), 8);
        // two agents: the two neighbours are the same link, given once
        assert_eq!(pairs(&both.links(2).expect("valid")), vec![(1, 0), (0, 1)]);
        assert_eq!(err_path(&one_way, 1), "");
        assert_eq!(err_path(&TopologyConfig::Ring { weight: -1.0, bidirectional: false }, 3), "weight");
    }

    #[test]
    fn complete_links_every_ordered_pair() {
        let t = TopologyConfig::Complete { weight: 0.5 };
        let links = t.links(4).expect("valid");
        assert_eq!(links.len(), 12);
        assert!(links.iter().all(|e| e.from != e.to && e.weight == 0.5));
    }
}
