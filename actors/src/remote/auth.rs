//! Admission: the shared secret, the HMAC-SHA256 proofs of knowing it, and
//! the rule for listening without one.
//!
//! No Radiance counterpart (rpiece trusts whoever can write the shared
//! files). The secret never crosses the wire: each side sends a fresh random
//! nonce and the other answers HMAC(secret, label || nonce || its identity);
//! answers are checked in constant time. The labels differ per direction, so
//! a proof cannot be reflected back to its sender.

use std::net::SocketAddr;
use std::path::{Path, PathBuf};

use hmac::{Hmac, Mac};
use sha2::Sha256;

use super::frame::NodeId;

/// The environment variable holding the shared secret.
pub const TOKEN_ENV: &str = "RADFARM_TOKEN";

/// Bytes of a challenge nonce.
pub const NONCE_LEN: usize = 32;

/// Who proves what: the client answers the server's nonce, the server the client's.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Prover {
    /// The dialing node.
    Client,
    /// The listening node.
    Server,
}

/// The farm's shared secret. Its `Debug` does not show it.
#[derive(Clone, PartialEq, Eq)]
pub struct Secret(Vec<u8>);

impl std::fmt::Debug for Secret {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        write!(f, "Secret({} bytes)", self.0.len())
    }
}

/// Why no secret could be had, or why listening is refused.
#[derive(Debug, thiserror::Error, PartialEq, Eq)]
pub enum AdmissionError {
    /// The token file could not be read.
    #[error("cannot read token file {path}: {reason}")]
    TokenFile {
        /// The file.
        path: PathBuf,
        /// The OS error.
        reason: String,
    },
    /// The token is empty (after trimming surrounding white space).
    #[error("the shared secret from {0} is empty")]
    Empty(String),
    /// Listening beyond loopback with no secret and no `--insecure`.
    #[error("refusing to listen on {0} without a shared secret: set RADFARM_TOKEN or --token-file, or pass --insecure")]
    InsecureListen(SocketAddr),
}

impl Secret {
    /// A secret from its bytes; surrounding white space is trimmed.
    pub fn new(token: &str, origin: &str) -> Result<Secret, AdmissionError> {
        let t = token.trim();
        if t.is_empty() {
            return Err(AdmissionError::Empty(origin.to_string()));
        }
        Ok(Secret(t.as_bytes().to_vec()))
    }

    /// The secret from `token_file` if given, else from `RADFARM_TOKEN`, else none.
    pub fn from_env_or_file(token_file: Option<&Path>) -> Result<Option<Secret>, AdmissionError> {
        Secret::resolve(token_file, std::env::var(TOKEN_ENV).ok())
    }

    /// [`Secret::from_env_or_file`] with the environment value given.
    pub fn resolve(
        token_file: Option<&Path>,
        env_value: Option<String>,
    ) -> Result<Option<Secret>, AdmissionError> {
        if let Some(path) = token_file {
            let text = std::fs::read_to_string(path).map_err(|e| AdmissionError::TokenFile {
                path: path.to_path_buf(),
                reason: e.to_string(),
            })?;
            return Secret::new(&text, &path.display().to_string()).map(Some);
        }
        match env_value {
            Some(v) => Secret::new(&v, TOKEN_ENV).map(Some),
            None => Ok(None),
        }
    }
}

/// Whether a server may listen on `addr`: beyond loopback it needs a secret,
/// unless `insecure` is set.
pub fn check_listen(
    addr: SocketAddr,
    secret: Option<&Secret>,
    insecure: bool,
) -> Result<(), AdmissionError> {
    if addr.ip().to_canonical().is_loopback() || secret.is_some() || insecure {
        Ok(())
    } else {
        Err(AdmissionError::InsecureListen(addr))
    }
}

fn keyed(secret: Option<&Secret>, prover: Prover, nonce: &[u8], who: &NodeId) -> Hmac<Sha256> {
    // With no secret on either side the key is empty: the handshake still
    // runs, and a node with a secret never admits (or trusts) one without.
    let key = secret.map_or(&[][..], |s| &s.0[..]);
    let mut mac = Hmac::<Sha256>::new_from_slice(key).expect("HMAC takes any key length");
    mac.update(match prover {
        Prover::Client => b"radfarm client proof\0",
        Prover::Server => b"radfarm server proof\0",
    });
    mac.update(nonce);
    mac.update(who.id.as_bytes());
    mac.update(&[0]);
    mac.update(&who.incarnation.to_be_bytes());
    mac
}

/// The proof that `who` (a `prover`) knows the secret, over the other side's `nonce`.
pub fn prove(secret: Option<&Secret>, prover: Prover, nonce: &[u8], who: &NodeId) -> Vec<u8> {
    keyed(secret, prover, nonce, who)
        .finalize()
        .into_bytes()
        .to_vec()
}

/// Checks a proof in constant time.
pub fn verify(
    secret: Option<&Secret>,
    prover: Prover,
    nonce: &[u8],
    who: &NodeId,
    proof: &[u8],
) -> bool {
    keyed(secret, prover, nonce, who)
        .verify_slice(proof)
        .is_ok()
}

/// A fresh random nonce.
pub fn nonce() -> Vec<u8> {
    let mut n = vec![0u8; NONCE_LEN];
    rand::fill(&mut n[..]);
    n
}

#[cfg(test)]
mod tests {
    use super::*;

    fn node() -> NodeId {
        NodeId {
            id: "w1".into(),
            incarnation: 7,
        }
    }

    #[test]
    fn proofs_check_secret_nonce_identity_and_direction() {
        let s = Secret::new("s3cret", "test").unwrap();
        let other = Secret::new("other", "test").unwrap();
        let n = nonce();
        let p = prove(Some(&s), Prover::Client, &n, &node());
        assert_eq!(p.len(), 32);
        assert!(verify(Some(&s), Prover::Client, &n, &node(), &p));
        assert!(!verify(Some(&other), Prover::Client, &n, &node(), &p));
        assert!(!verify(None, Prover::Client, &n, &node(), &p));
        assert!(!verify(Some(&s), Prover::Server, &n, &node(), &p));
        assert!(!verify(Some(&s), Prover::Client, &nonce(), &node(), &p));
        let reborn = NodeId {
            incarnation: 8,
            ..node()
        };
        assert!(!verify(Some(&s), Prover::Client, &n, &reborn, &p));
        assert!(!verify(Some(&s), Prover::Client, &n, &node(), &p[..31]));
    }

    #[test]
    fn nonces_are_fresh() {
        assert_ne!(nonce(), nonce());
    }

    #[test]
    fn secret_comes_from_file_first_then_env() {
        let dir = std::env::temp_dir().join(format!("radfarm-auth-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let file = dir.join("token");
        std::fs::write(&file, "from-file\n").unwrap();
        let got = Secret::resolve(Some(&file), Some("from-env".into())).unwrap();
        assert_eq!(got, Some(Secret::new("from-file", "x").unwrap()));
        let got = Secret::resolve(None, Some(" from-env ".into())).unwrap();
        assert_eq!(got, Some(Secret::new("from-env", "x").unwrap()));
        assert_eq!(Secret::resolve(None, None).unwrap(), None);
        std::fs::write(&file, "  \n").unwrap();
        let err = Secret::resolve(Some(&file), None).unwrap_err();
        assert_eq!(
            err.to_string(),
            format!("the shared secret from {} is empty", file.display())
        );
        let missing = dir.join("absent");
        let err = Secret::resolve(Some(&missing), None).unwrap_err();
        assert!(err
            .to_string()
            .starts_with(&format!("cannot read token file {}: ", missing.display())));
        std::fs::remove_dir_all(&dir).unwrap();
        assert_eq!(
            format!("{:?}", Secret::new("abc", "x").unwrap()),
            "Secret(3 bytes)"
        );
    }

    #[test]
    fn listening_beyond_loopback_needs_a_secret_or_insecure() {
        let s = Secret::new("k", "test").unwrap();
        for ok in ["127.0.0.1:7000", "[::1]:7000", "[::ffff:127.0.0.1]:7000"] {
            assert_eq!(
                check_listen(ok.parse().unwrap(), None, false),
                Ok(()),
                "{ok}"
            );
        }
        let any: SocketAddr = "0.0.0.0:7000".parse().unwrap();
        assert_eq!(
            check_listen(any, None, false).unwrap_err().to_string(),
            "refusing to listen on 0.0.0.0:7000 without a shared secret: \
             set RADFARM_TOKEN or --token-file, or pass --insecure"
        );
        assert_eq!(check_listen(any, Some(&s), false), Ok(()));
        assert_eq!(check_listen(any, None, true), Ok(()));
        let lan: SocketAddr = "192.168.1.5:7000".parse().unwrap();
        assert!(check_listen(lan, None, false).is_err());
    }
}
