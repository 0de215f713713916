//! Renders across processes on loopback (issue 7): `render --listen` and
//! `render worker` give the image of one process, bit for bit, at -ab 0
//! with `--strategy window`; a worker killed with -9 or frozen with
//! SIGSTOP is lost and its pieces redone; a restarted worker rejoins as a
//! new member; a wrong secret is refused with a clear message; malformed
//! connections are closed while the render goes on. Every wait is on a
//! line of standard error, never a sleep. Workers given `--slow-pieces`
//! hold their pieces long enough for the test to act while they do.

mod remote;

use remote::{count, reference, server, worker};
use std::io::Write;
use std::net::TcpStream;
use std::time::Instant;

fn stats(path: &std::path::Path) -> serde_json::Value {
    let text = std::fs::read_to_string(path).expect("stats written");
    serde_json::from_str::<serde_json::Value>(&text).unwrap()["farm"].clone()
}

#[test]
fn two_workers_render_the_image_of_one_process() {
    let dir = tempfile::tempdir().unwrap();
    let single = reference(dir.path());
    let out = dir.path().join("remote.hdr");
    let (srv, addr) = server(&out, &["--wait-workers", "2"], &[]);
    let w1 = worker(&addr, "w1", dir.path(), &[], &[]);
    let w2 = worker(&addr, "w2", dir.path(), &[], &[]);
    let (code, lines) = srv.finish();
    assert_eq!(code, Some(0), "{lines:#?}");
    assert_eq!(count(&lines, "joined as client"), 2, "{lines:#?}");
    assert!(std::fs::read(&out).unwrap() == single, "image differs");
    for w in [w1, w2] {
        let (code, lines) = w.finish();
        assert_eq!(code, Some(0), "{lines:#?}");
        assert!(lines.iter().any(|l| l.contains("the job is done")));
    }
}

#[test]
fn a_worker_killed_mid_render_is_lost_at_once_and_its_pieces_redone() {
    let dir = tempfile::tempdir().unwrap();
    let single = reference(dir.path());
    let (out, json) = (dir.path().join("r.hdr"), dir.path().join("s.json"));
    let json_arg = json.display().to_string();
    let extra = ["--wait-workers", "2", "--stats", json_arg.as_str()];
    let (mut srv, addr) = server(&out, &extra, &[]);
    // w1 holds each piece for 20 s: it is mid-piece when killed.
    let w1 = worker(&addr, "w1", dir.path(), &["--slow-pieces", "20000"], &[]);
    let _w2 = worker(&addr, "w2", dir.path(), &[], &[]);
    srv.wait_for("worker w1 joined");
    srv.wait_for("worker w2 joined");
    w1.signal(libc::SIGKILL);
    let killed = Instant::now();
    let left = srv.wait_for("worker w1 (client");
    eprintln!("kill -9 detected after {:?}: {left}", killed.elapsed());
    // Detected by the socket closing, not by heartbeat silence.
    assert!(left.contains("left") && !left.contains("silent"), "{left}");
    let (code, lines) = srv.finish();
    assert_eq!(code, Some(0), "{lines:#?}");
    assert!(std::fs::read(&out).unwrap() == single, "image differs");
    let farm = stats(&json);
    assert_eq!(farm["lost_clients"], 1, "{farm}");
    assert!(farm["reassigned"].as_u64().unwrap() >= 1, "{farm}");
}

#[test]
fn a_frozen_worker_is_lost_by_heartbeat() {
    let dir = tempfile::tempdir().unwrap();
    let single = reference(dir.path());
    let out = dir.path().join("r.hdr");
    let hb = ["--heartbeat-timeout", "2"];
    let extra = ["--wait-workers", "2", hb[0], hb[1]];
    let (mut srv, addr) = server(&out, &extra, &[]);
    let slow = ["--slow-pieces", "20000", hb[0], hb[1]];
    let w1 = worker(&addr, "w1", dir.path(), &slow, &[]);
    let _w2 = worker(&addr, "w2", dir.path(), &hb, &[]);
    srv.wait_for("worker w1 joined");
    srv.wait_for("worker w2 joined");
    w1.signal(libc::SIGSTOP);
    let left = srv.wait_for("worker w1 (client");
    assert!(left.contains("past the heartbeat timeout"), "{left}");
    let (code, lines) = srv.finish();
    assert_eq!(code, Some(0), "{lines:#?}");
    assert!(std::fs::read(&out).unwrap() == single, "image differs");
    drop(w1); // SIGKILL ends it, stopped or not
}

#[test]
fn the_last_worker_leaving_makes_the_server_wait_and_a_restart_rejoins() {
    let dir = tempfile::tempdir().unwrap();
    let single = reference(dir.path());
    let out = dir.path().join("r.hdr");
    let (mut srv, addr) = server(&out, &[], &[]);
    let w1 = worker(&addr, "w1", dir.path(), &["--slow-pieces", "20000"], &[]);
    srv.wait_for("worker w1 joined as client 0");
    w1.signal(libc::SIGKILL);
    srv.wait_for("every worker has left; waiting for another to join");
    // The same name, a new incarnation: a new member.
    let again = worker(&addr, "w1", dir.path(), &[], &[]);
    srv.wait_for("worker w1 joined as client 1");
    let (code, lines) = srv.finish();
    assert_eq!(code, Some(0), "{lines:#?}");
    assert!(std::fs::read(&out).unwrap() == single, "image differs");
    // Two processes, two connections: no reconnect storm.
    assert_eq!(count(&lines, "connected (connection"), 2, "{lines:#?}");
    assert_eq!(again.finish().0, Some(0));
}

#[test]
fn a_wrong_secret_is_refused_with_a_clear_message() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("r.hdr");
    let token = dir.path().join("token");
    std::fs::write(&token, "beta\n").unwrap();
    let (mut srv, addr) = server(&out, &[], &[("RADFARM_TOKEN", "alpha")]);
    let token_arg = token.display().to_string();
    let w = worker(&addr, "w1", dir.path(), &["--token-file", &token_arg], &[]);
    let (code, lines) = w.finish();
    assert_eq!(code, Some(1), "{lines:#?}");
    let last = lines.last().unwrap();
    assert!(
        last.starts_with("render worker: ")
            && last.contains("did not prove knowledge of the shared secret"),
        "{lines:#?}"
    );
    let refused = srv.wait_for("refused a connection from 127.0.0.1:");
    assert!(refused.contains("shared secret"), "{refused}");
}

/// Opens a connection, writes `bytes`, ends the stream.
fn send_raw(addr: &str, bytes: &[u8]) {
    let mut s = TcpStream::connect(addr).unwrap();
    let _ = s.write_all(bytes);
    let _ = s.shutdown(std::net::Shutdown::Write);
}

#[test]
fn malformed_connections_are_closed_and_the_render_goes_on() {
    let dir = tempfile::tempdir().unwrap();
    let single = reference(dir.path());
    let out = dir.path().join("r.hdr");
    let (mut srv, addr) = server(&out, &[], &[]);
    // The render is under way (w1 holds its pieces) and cannot end before
    // w2, which starts after the attacks.
    let _w1 = worker(&addr, "w1", dir.path(), &["--slow-pieces", "1500"], &[]);
    srv.wait_for("worker w1 joined");
    let mut random = vec![0x9eu8; 64];
    let mut x = 0x2545_f491u32;
    for b in random.iter_mut().skip(1) {
        x ^= x << 13;
        x ^= x >> 17;
        x ^= x << 5;
        *b = x as u8;
    }
    let mut truncated = 100u32.to_be_bytes().to_vec();
    truncated.extend_from_slice(&[1; 10]);
    let mut garbage = 5u32.to_be_bytes().to_vec();
    garbage.extend_from_slice(&[0xc1; 5]);
    let attacks: [(&[u8], &str); 4] = [
        (&random, "refused a connection"),
        (&truncated, "connection closed inside a frame"),
        (&[0xff, 0xff, 0xff, 0xff], "exceeds the cap"),
        (&garbage, "undecodable message"),
    ];
    for (bytes, why) in attacks {
        send_raw(&addr, bytes);
        let line = srv.wait_for(why);
        assert!(line.contains("refused a connection from"), "{line}");
        srv.seen.retain(|l| !l.contains(why));
    }
    unknown_actor(&addr);
    let line = srv.wait_for("worker intruder left before joining");
    assert!(
        line.contains("message for unknown actor Client(ClientId(99))"),
        "{line}"
    );
    let _w2 = worker(&addr, "w2", dir.path(), &[], &[]);
    let (code, lines) = srv.finish();
    assert_eq!(code, Some(0), "{lines:#?}");
    assert!(std::fs::read(&out).unwrap() == single, "image differs");
}

/// An admitted connection that sends a frame for an actor the server does
/// not host; returns once the server has closed it.
fn unknown_actor(addr: &str) {
    use radfarm_actors::messages::{ClientId, ToClient};
    use radfarm_actors::remote::{
        connect, ActorName, Directory, Envelope, Event, Mail, NodeId, TransportConfig,
    };
    let rt = tokio::runtime::Runtime::new().unwrap();
    rt.block_on(async {
        let cfg = TransportConfig::new(NodeId::new("intruder"), None, Directory::worker());
        let (peer, mut events) = connect::<Mail>(addr, &cfg).await.unwrap();
        let env = Envelope {
            to: ActorName::Client(ClientId(99)),
            body: Mail::Client(ToClient::Drain),
        };
        peer.send(&env).await.unwrap();
        loop {
            match events.recv().await {
                Some(Event::Down { .. }) | None => break,
                Some(_) => continue,
            }
        }
    });
}

#[test]
fn listening_beyond_loopback_needs_a_secret_and_bad_addresses_are_named() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("r.hdr").display().to_string();
    let mut args = remote::scene_args();
    args.extend(["--listen", "0.0.0.0:0", "--clients", "0", "-o", &out].map(String::from));
    let (code, lines) = remote::Proc::start(&args, &[]).finish();
    assert_eq!(code, Some(1), "{lines:#?}");
    assert!(
        lines.iter().any(|l| l.contains(
            "refusing to listen on 0.0.0.0:0 without a shared secret: \
             set RADFARM_TOKEN or --token-file, or pass --insecure"
        )),
        "{lines:#?}"
    );
    let n = args.len();
    args[n - 5] = "no-such-address".into();
    let (code, lines) = remote::Proc::start(&args, &[]).finish();
    assert_eq!(code, Some(1), "{lines:#?}");
    assert!(
        lines
            .iter()
            .any(|l| l.contains("bad --listen address \"no-such-address\"")),
        "{lines:#?}"
    );
    let argv = ["worker", "--connect", "no-such-address"].map(String::from);
    let (code, lines) = remote::Proc::start(&argv, &[]).finish();
    assert_eq!(code, Some(1), "{lines:#?}");
    assert!(
        lines[0].starts_with("render worker: bad --connect address \"no-such-address\""),
        "{lines:#?}"
    );
}
