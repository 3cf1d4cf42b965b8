//! PNG/TIFF in and out, converted to and from [`crate::reference::Frame`].
