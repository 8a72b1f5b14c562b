//! The `topology` of the `[network]` section: who talks to whom, and the weights `c_ij`.

use serde::{Deserialize, Serialize};

/// A directed link: agent `j = from` sends to agent `i = to` with weight `c_ij`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Edge {
    /// index of the sending agent `j`
    pub from: usize,
    /// index of the receiving agent `i`
    pub to: usize,
    /// consensus weight `c_ij` [N s/m or -], > 0
    pub weight: f64,
}

/// The communication graph of the scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum TopologyConfig {
    /// an explicit list of directed links
    Directed {
        /// the links, each `from -> to` at most once
        edges: Vec<Edge>,
    },
    /// a weighted adjacency matrix, P0/P1 convention: row `i` = receiver, column `j` = sender
    Adjacency {
        /// `matrix[i][j] = c_ij` (0 = no link), `n x n`, zero diagonal
        matrix: Vec<Vec<f64>>,
    },
    /// `i-1 -> i` for every agent, wrapping around (and `i+1 -> i` if bidirectional)
    Ring {
        /// weight `c_ij` of every link, > 0
        weight: f64,
        /// also send the other way round the ring
        #[serde(default)]
        bidirectional: bool,
    },
    /// every agent sends to every other agent
    Complete {
        /// weight `c_ij` of every link, > 0
        weight: f64,
    },
}
