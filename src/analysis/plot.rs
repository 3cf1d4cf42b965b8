//! The trade-off figure.
