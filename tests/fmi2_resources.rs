//! fmuResourceLocation (issue 14, item 1): fmi2Instantiate accepts NULL, "" and any string, since
//! the FMU reads no resources and importers pass NULL or "" when the archive has no resources/
//! folder. An unusual location is noted once at logEvents (status fmi2OK), never refused.

use std::ffi::CStr;

use tanker_slosh::fmi2::api::*;
use tanker_slosh::fmi2::types::*;

mod common;
use common::Fmu;

/// Runs 3 s of a steer step in vehicle mode and returns (roll_angle, load_transfer_ratio) after
/// every step.
fn run(f: &Fmu) -> Vec<(f64, f64)> {
    assert_eq!(
        unsafe { fmi2SetupExperiment(f.c, 0, 0.0, 0.0, 0, 0.0) },
        Fmi2Status::Ok
    );
    assert_eq!(f.set("steer", 0.05), Fmi2Status::Ok);
    assert_eq!(unsafe { fmi2EnterInitializationMode(f.c) }, Fmi2Status::Ok);
    assert_eq!(unsafe { fmi2ExitInitializationMode(f.c) }, Fmi2Status::Ok);
    let (dt, mut t) = (0.01, 0.0);
    (0..300)
        .map(|_| {
            assert!(matches!(
                f.step(t, dt),
                Fmi2Status::Ok | Fmi2Status::Warning
            ));
            t += dt;
            (f.get("roll_angle"), f.get("load_transfer_ratio"))
        })
        .collect()
}

/// Rests on a fact of the model, not of its output: the location enters nothing but the log, so an
/// instance at any location runs bit for bit like one at the usual file: URI, and the log says
/// exactly once, at logEvents, that the location is unusual and why.
#[test]
fn any_resource_location_is_accepted_and_an_unusual_one_is_logged_at_log_events() {
    let usual = Fmu::at(Some(c"file:///tmp/TankerSlosh/resources"), true);
    assert!(usual.messages().is_empty(), "{:?}", usual.messages());
    let want = run(&usual);
    assert!(
        want.last().unwrap().0.abs() > 1e-3,
        "the steer rolls the vehicle"
    );

    let cases: [(Option<&CStr>, &str, &str); 7] = [
        (None, "fmuResourceLocation = NULL", "missing"),
        (Some(c""), "fmuResourceLocation = \"\"", "empty"),
        (
            Some(c"resources"),
            "fmuResourceLocation = \"resources\"",
            "not a URI",
        ),
        (
            Some(c"../TankerSlosh/resources"),
            "\"../TankerSlosh/resources\"",
            "not a URI",
        ),
        (
            Some(c"http://example.com/fmu/resources"),
            "\"http://example.com/fmu/resources\"",
            "not a file: URI",
        ),
        (
            Some(c"file:resources"),
            "\"file:resources\"",
            "without an absolute path",
        ),
        (
            Some(c"1f%%:/\n\x7f\xff"),
            "fmuResourceLocation = \"1f%%:/\n\x7f\u{fffd}\"",
            "not a URI",
        ),
    ];
    for (loc, shown, why) in cases {
        let f = Fmu::at(loc, true);
        let m = f.messages();
        assert_eq!(m.len(), 1, "{loc:?}: one message, got {m:?}");
        assert_eq!(
            (m[0].status, m[0].category.as_str()),
            (Fmi2Status::Ok, "logEvents"),
            "{loc:?}"
        );
        assert!(
            m[0].text.starts_with("fmi2Instantiate: "),
            "{:?}",
            m[0].text
        );
        assert!(
            m[0].text.contains(shown) && m[0].text.contains(why) && m[0].text.contains("accepted"),
            "{loc:?}: {:?}",
            m[0].text
        );
        f.clear();
        assert_eq!(run(&f), want, "{loc:?}");
        assert!(
            f.messages().iter().all(|m| m.status != Fmi2Status::Error),
            "{:?}",
            f.messages()
        );

        // With logging off the location is accepted silently.
        let quiet = Fmu::at(loc, false);
        assert!(
            quiet.messages().is_empty(),
            "{loc:?}: {:?}",
            quiet.messages()
        );
    }
    // The usual kinds of file: URI log nothing.
    for loc in [
        c"file:///tmp/r/",
        c"file://localhost/tmp/r",
        c"FILE:/tmp/r",
        c"file:///C:/fmu/resources",
    ] {
        let f = Fmu::at(Some(loc), true);
        assert!(f.messages().is_empty(), "{loc:?}: {:?}", f.messages());
    }
}
