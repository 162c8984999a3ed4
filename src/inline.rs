//! Storage sized for the layouts the library meets (docs/models.md, "Design optimisation"):
//! the small stacks of the least-squares solves (rows of the stacked system, a thin SVD's U,
//! null spaces) of up to [`INLINE_CONTACTS`] contacts live in place, without heap allocation,
//! so that the design loop rebuilds K and the linear response without allocating; larger
//! layouts spill to the heap and work the same.

use nalgebra::Vector3;
use smallvec::SmallVec;

/// Contacts kept in place: every shipped layout and the design loop's (issue-sized) layouts.
pub const INLINE_CONTACTS: usize = 8;

/// One value per contact.
pub type PerContact<T> = SmallVec<[T; INLINE_CONTACTS]>;

/// The rows of a stacked least-squares system: up to two per contact (drive and lateral).
pub type Rows = SmallVec<[Vector3<f64>; 2 * INLINE_CONTACTS]>;

/// Row i of U of a thin SVD, for each row of a [`Rows`] stack.
pub type RowsOfU = SmallVec<[[f64; 3]; 2 * INLINE_CONTACTS]>;

/// Up to three directions in ℝ³ (a null space, a basis).
pub type Directions = SmallVec<[Vector3<f64>; 3]>;
