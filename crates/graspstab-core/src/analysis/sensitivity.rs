//! Sensitivities (filled next).
