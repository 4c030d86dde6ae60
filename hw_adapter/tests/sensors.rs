//! NatNet and RDT clients against the loopback servers on 127.0.0.1.
#![allow(clippy::needless_range_loop)] // index loops over the four pose / wrench components read clearer

mod common;

use std::time::{Duration, Instant};

use hw_adapter::config::{NatNetConfig, NetFtConfig};
use hw_adapter::loopback::{
    bodies_at, NatNetScene, NatNetServer, NatNetServerOptions, RdtScene, RdtServer,
};
use hw_adapter::natnet::{wire::Version, NatNetClient};
use hw_adapter::netft::{wire, NetFtClient};

fn natnet_cfg(port: u16, version: &str) -> NatNetConfig {
    NatNetConfig {
        server: "127.0.0.1".into(),
        command_port: port,
        data_port: 0,
        local_address: "127.0.0.1".into(),
        multicast: false,
        multicast_group: "239.255.42.99".into(),
        version: version.into(),
        fixed_body_id: 1,
        mobile_body_id: 2,
        fixed_origin_in_body: [0.0; 3],
        mobile_origin_in_body: [0.0; 3],
        max_age_s: 0.05,
    }
}

const X: [f64; 4] = [0.02, 0.76, 0.05, -0.3];

fn scene() -> NatNetScene {
    NatNetScene {
        bodies: bodies_at(X, 1, 2),
        silent: false,
        drop_every: 0,
        malformed: 0,
    }
}

/// Polls every 10 ms (like the loop) until `pred` holds or 2 s pass.
fn poll_until<T>(mut poll: impl FnMut() -> T, pred: impl Fn(&T) -> bool) -> T {
    let t0 = Instant::now();
    loop {
        let v = poll();
        if pred(&v) || t0.elapsed() > Duration::from_secs(2) {
            return v;
        }
        std::thread::sleep(Duration::from_millis(10));
    }
}

#[test]
fn natnet_unicast_3_and_4_give_the_pose() {
    for v in [Version::new(3, 1), Version::new(4, 0), Version::new(4, 1)] {
        let srv = NatNetServer::start(
            NatNetServerOptions {
                version: v,
                command_port: 0,
                rate_hz: 120.0,
                multicast: None,
            },
            scene(),
        )
        .unwrap();
        let mut c = NatNetClient::connect(&natnet_cfg(srv.command_addr.port(), "auto")).unwrap();
        assert_eq!(c.version(), v, "version learnt from NAT_SERVERINFO");
        let r = poll_until(|| c.poll(Instant::now()), |r| r.is_ok());
        assert!(r.is_ok(), "{v}: {:?}", r.fault);
        for i in 0..4 {
            assert!(
                (r.value[i] - X[i]).abs() < 1e-5,
                "{v} component {i}: {} vs {}",
                r.value[i],
                X[i]
            );
        }
    }
}

#[test]
fn natnet_multicast_on_loopback() {
    let group: std::net::Ipv4Addr = "239.255.42.99".parse().unwrap();
    let data_port = common::free_udp_port();
    let srv = match NatNetServer::start(
        NatNetServerOptions {
            version: Version::new(4, 1),
            command_port: 0,
            rate_hz: 120.0,
            multicast: Some((group, data_port)),
        },
        scene(),
    ) {
        Ok(s) => s,
        Err(e) => panic!("cannot send multicast on loopback (the test needs it): {e}"),
    };
    let mut cfg = natnet_cfg(srv.command_addr.port(), "4.1");
    cfg.multicast = true;
    cfg.data_port = data_port;
    let mut c = match NatNetClient::connect(&cfg) {
        Ok(c) => c,
        Err(e) => panic!("cannot join a multicast group on loopback (the test needs it): {e}"),
    };
    let r = poll_until(|| c.poll(Instant::now()), |r| r.is_ok());
    assert!(r.is_ok(), "{:?}", r.fault);
    assert!((r.value[3] - X[3]).abs() < 1e-5);
}

#[test]
fn natnet_faults_are_named() {
    let srv = NatNetServer::start(
        NatNetServerOptions {
            version: Version::new(4, 1),
            command_port: 0,
            rate_hz: 120.0,
            multicast: None,
        },
        scene(),
    )
    .unwrap();
    let mut c = NatNetClient::connect(&natnet_cfg(srv.command_addr.port(), "4.1")).unwrap();
    assert!(poll_until(|| c.poll(Instant::now()), |r| r.is_ok()).is_ok());

    // Packet loss of every other frame: 60 Hz still within the watchdog.
    srv.set(|s| s.drop_every = 2);
    std::thread::sleep(Duration::from_millis(100));
    assert!(c.poll(Instant::now()).is_ok());
    srv.set(|s| s.drop_every = 0);

    // Tracking lost on the mobile body.
    srv.set(|s| s.bodies[1].params = 0);
    let r = poll_until(|| c.poll(Instant::now()), |r| r.fault.is_some());
    assert_eq!(
        r.fault.as_ref().map(|f| f.name()),
        Some("mocap_tracking_lost"),
        "{:?}",
        r.fault
    );
    srv.set(|s| s.bodies = bodies_at(X, 1, 2));
    assert!(poll_until(|| c.poll(Instant::now()), |r| r.is_ok()).is_ok());

    // A body missing from the frames.
    srv.set(|s| s.bodies.truncate(1));
    let r = poll_until(|| c.poll(Instant::now()), |r| r.fault.is_some());
    assert_eq!(r.fault.map(|f| f.name()), Some("mocap_body_missing"));
    srv.set(|s| s.bodies = bodies_at(X, 1, 2));
    assert!(poll_until(|| c.poll(Instant::now()), |r| r.is_ok()).is_ok());

    // Malformed (truncated) frames.
    srv.set(|s| s.malformed = 1);
    let r = poll_until(|| c.poll(Instant::now()), |r| r.fault.is_some());
    assert_eq!(
        r.fault.as_ref().map(|f| f.name()),
        Some("mocap_malformed"),
        "{:?}",
        r.fault
    );
    assert!(c.frames_malformed >= 1);

    // A silent stream: stale after max_age.
    srv.set(|s| s.silent = true);
    let t0 = Instant::now();
    let r = poll_until(
        || c.poll(Instant::now()),
        |r| r.fault.as_ref().is_some_and(|f| f.name() == "mocap_stale"),
    );
    assert_eq!(r.fault.map(|f| f.name()), Some("mocap_stale"));
    assert!(t0.elapsed() < Duration::from_millis(200));
}

fn netft_cfg(port: u16) -> NetFtConfig {
    NetFtConfig {
        address: "127.0.0.1".into(),
        port,
        counts_per_force: 1_000_000.0,
        counts_per_torque: 1_000_000.0,
        bias_on_start: false,
        rotation: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        origin_in_platform: [0.0; 3],
        sign: 1.0,
        max_age_s: 0.05,
        max_sequence_gap: 10,
    }
}

#[test]
fn rdt_start_bias_and_scaling() {
    // Fx 12.5 N, Fy 1 N, Fz -40 N, Tx 0.1, Ty 2 N m, Tz -3 N m.
    let counts = [
        12_500_000,
        1_000_000,
        -40_000_000,
        100_000,
        2_000_000,
        -3_000_000,
    ];
    let srv = RdtServer::start(
        0,
        1000.0,
        RdtScene {
            counts,
            ..RdtScene::default()
        },
    )
    .unwrap();
    let mut c = NetFtClient::start(&netft_cfg(srv.addr.port())).unwrap();
    let r = poll_until(|| c.poll(Instant::now()), |r| r.is_ok());
    assert!(r.is_ok(), "{:?}", r.fault);
    let want = [12.5, -40.0, 2.0, -3.0];
    for i in 0..4 {
        assert!((r.value[i] - want[i]).abs() < 1e-9, "{i}: {}", r.value[i]);
    }
    assert_eq!(srv.commands()[0], wire::CMD_START_REALTIME);
    c.bias().unwrap();
    let r = poll_until(
        || c.poll(Instant::now()),
        |r| r.value.iter().all(|v| v.abs() < 1e-12),
    );
    assert_eq!(r.value, [0.0; 4], "biased");
    assert!(srv.commands().contains(&wire::CMD_SET_BIAS));
    drop(c);
    std::thread::sleep(Duration::from_millis(20));
    assert_eq!(
        srv.commands().last(),
        Some(&wire::CMD_STOP),
        "stop sent on close"
    );
}

#[test]
fn rdt_platform_transform_moves_moments_to_o_m() {
    let mut cfg = netft_cfg(1);
    // Sensor 0.1 m above O_m along z, axes rotated 90 degrees about z.
    cfg.rotation = [[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]];
    cfg.origin_in_platform = [0.0, 0.0, 0.1];
    let srv = RdtServer::start(0, 1000.0, RdtScene::default()).unwrap();
    cfg.port = srv.addr.port();
    let c = NetFtClient::start(&cfg).unwrap();
    // 10 N along the sensor's y = the platform's -x.
    let rec = wire::Record {
        rdt_sequence: 1,
        ft_sequence: 1,
        status: 0,
        counts: [0, 10_000_000, 0, 0, 0, 0],
    };
    let w = c.platform_wrench(&rec);
    // F = (-10, 0, 0); M about O_m = r x F = (0, 0, 0.1) x (-10, 0, 0) = (0, -1, 0).
    assert!(
        (w[0] + 10.0).abs() < 1e-12
            && w[1].abs() < 1e-12
            && (w[2] + 1.0).abs() < 1e-12
            && w[3].abs() < 1e-12,
        "{w:?}"
    );
}

#[test]
fn rdt_faults_are_named() {
    let srv = RdtServer::start(0, 1000.0, RdtScene::default()).unwrap();
    let mut c = NetFtClient::start(&netft_cfg(srv.addr.port())).unwrap();
    assert!(poll_until(|| c.poll(Instant::now()), |r| r.is_ok()).is_ok());

    srv.set(|s| s.status = 0x8000_0001);
    let r = poll_until(|| c.poll(Instant::now()), |r| r.fault.is_some());
    let f = r.fault.unwrap();
    assert_eq!(f.name(), "ft_status");
    assert!(f.to_string().contains("0x80000001"));
    srv.set(|s| s.status = 0);
    assert!(poll_until(|| c.poll(Instant::now()), |r| r.is_ok()).is_ok());

    srv.set(|s| s.skip = 50);
    let r = poll_until(|| c.poll(Instant::now()), |r| r.fault.is_some());
    assert_eq!(r.fault.map(|f| f.name()), Some("ft_sequence_gap"));
    assert!(c.records_lost >= 50);

    srv.set(|s| s.malformed = 1);
    let r = poll_until(|| c.poll(Instant::now()), |r| r.fault.is_some());
    assert_eq!(r.fault.map(|f| f.name()), Some("ft_malformed"));

    srv.set(|s| s.silent = true);
    let r = poll_until(
        || c.poll(Instant::now()),
        |r| r.fault.as_ref().is_some_and(|f| f.name() == "ft_stale"),
    );
    assert_eq!(r.fault.map(|f| f.name()), Some("ft_stale"));
}
