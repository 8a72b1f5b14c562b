//! Spatial indexing for large swarms: a uniform cell grid answers range-limited neighbour
//! queries and the closest pair without visiting all `n (n - 1) / 2` pairs, with exactly
//! the answers of the all-pairs loops (same sets, same order, same floating-point values).

pub mod cell_grid;
pub mod closest_pair;
pub mod pairwise;
pub mod range_query;

pub use cell_grid::CellGrid;
pub use closest_pair::ClosestPairSearch;
pub use range_query::sense_within;
