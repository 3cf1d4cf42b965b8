//! What each arithmetic choice costs.
