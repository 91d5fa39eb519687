//! Two-sided certificates of kappa (docs/theory.md §7).
//!
//! *Upper half* (`kappa <= K`): two different fault sets of at most `K + 1`
//! nodes that no fault-free tester tells apart (the [`Witness`](crate::kappa::witness::Witness) pair).
//!
//! *Lower half* (`kappa >= K`): for every node `v` an *assignment*: every
//! node `u != v` sends one unit to a node of its closed in-neighbourhood
//! `N⁻[u] = {u} ∪ testers(u)` (by default to itself), `v` sends `2K + 2`
//! units into `N⁻[v]`, and no node receives more than two. Summing over any
//! set `S ∋ v` gives `2 |N⁻[S]| >= |S| + 2K + 1`, which is the closed form's
//! condition for `kappa >= K`. The assignment is the flow the engine builds
//! anyway; it is stored in compact form: the targets of `v`'s units, and
//! only the other nodes that moved their unit to a tester.
//!
//! [`check_lower`] and [`check_upper`] are the library's checkers; the
//! repository also ships an independent checker that shares no code with
//! this crate (`tools/check_certificate.py`).

mod check;
mod file;
mod stream;
mod view;
mod windows;

pub use check::{
    check_both, check_kappa_possible, check_local, check_lower, check_upper,
    kappa_with_certificate, local_certificates, lower_certificate, set_bound, CertificateViolation,
    LocalCertificate, LowerCertificate, NodeAssignment, CERTIFICATE_FORMAT,
};
pub use file::{
    CertificateFile, CertificateGraph, CertificateLocal, CertificateNode, CertificatePair,
    CertificateSource,
};
pub use view::Verified;
pub use windows::{
    CertificateWindow, VerifiedWindows, WindowPair, WindowPart, WindowsCertificateFile,
    WINDOWS_CERTIFICATE_FORMAT,
};
