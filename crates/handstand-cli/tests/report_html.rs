//! The study report of a small study (two presses, no uncertainty draws) as a browser would
//! get it: self-contained, every id unique, no negative zero, the explorer's data decimated.

mod common;
use common::*;

/// Every value of an `id="..."` attribute, in order.
fn ids(html: &str) -> Vec<&str> {
    html.split(" id=\"")
        .skip(1)
        .map(|rest| &rest[..rest.find('"').unwrap()])
        .collect()
}

/// The page without its scripts: what is printed as text and markup.
fn without_scripts(html: &str) -> String {
    let mut out = String::new();
    let mut rest = html;
    while let Some(start) = rest.find("<script") {
        out.push_str(&rest[..start]);
        let end = rest[start..].find("</script>").unwrap() + start + "</script>".len();
        rest = &rest[end..];
    }
    out.push_str(rest);
    out
}

#[test]
fn the_report_is_self_contained_with_unique_ids_and_an_explorer() {
    let out = scratch("report_html_small_study");
    let press = |n: u32| {
        format!(
            "{},{}",
            s(&example(&format!("subject{n}.csv"))),
            s(&example(&format!("subject{n}.toml")))
        )
    };
    let (p4, p5) = (press(4), press(5));
    ok(&[
        "study",
        "--out",
        s(&out),
        "--press",
        &p4,
        "--press",
        &p5,
        "--uncertainty",
        "0",
        "--quiet",
    ]);
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();

    let all = ids(&html);
    let mut sorted = all.clone();
    sorted.sort_unstable();
    sorted.dedup();
    assert_eq!(sorted.len(), all.len(), "duplicate ids among {all:?}");
    assert!(all.contains(&"fig3-p0-clip") && all.contains(&"fig5-p0-clip"));
    assert!(all.contains(&"explorer-data"));

    // Nothing fetched: the only URLs are the SVG namespace, the only links relative files.
    let namespace = "http://www.w3.org/2000/svg";
    assert_eq!(
        html.matches("http://").count(),
        html.matches(namespace).count(),
        "no http:// but the SVG namespace"
    );
    assert!(!html.contains("https://") && !html.contains("//cdn"));
    for attr in [" src=", "@import", "url(http", "<link", "<iframe"] {
        assert!(!html.contains(attr), "{attr}");
    }
    assert!(html.contains("name=\"viewport\""));

    // Numbers never print as negative zero (scripts hold code, not printed numbers).
    let text = without_scripts(&html);
    for zero in ["-0 ", "-0<", "-0.0 ", "-0.0<", "-0.00<", "(-0", "-0%"] {
        assert!(!text.contains(zero), "negative zero {zero:?} printed");
    }
    // Figure 5's caption says which way round the balance goes (CM behind: required below).
    assert!(text.contains("Required below actual: the CM is behind the wrist"));

    // Table 1 before Table 2, each wide table after its caption and a line saying it scrolls;
    // without uncertainty draws, no brackets to explain.
    let (t1, t2) = (
        text.find("Table 1. Selected parameters").unwrap(),
        text.find("Table 2. Temporal results").unwrap(),
    );
    assert!(t1 < t2, "Table 1 first");
    assert_eq!(
        text.matches("<p class=\"scroll-hint\">").count(),
        text.matches("<div class=\"scroll\"><table>").count()
    );
    assert!(!text.contains("Brackets [p05, p95]"));
    // Figure 2 on the paper's bars: a rail under every drawn wrist; subject 5's simulation in
    // a panel of its own, its film's last posture named for what it is.
    let fig2 = &text[text.find("id=\"fig2-p0\"").unwrap()..text.find("id=\"fig3-p0\"").unwrap()];
    assert_eq!(
        fig2.matches("<ellipse").count(),
        fig2.matches("<polyline").count()
    );
    assert_eq!(
        fig2.matches(": simulation to the handstand</text>").count(),
        1
    );
    assert!(fig2.contains(">FP, short of handstand</text>"));

    // The explorer's data: both presses, film and simulation, at most 200 samples a series,
    // the joints relative to the wrist.
    let open = "<script type=\"application/json\" id=\"explorer-data\">";
    let start = html.find(open).unwrap() + open.len();
    let end = html[start..].find("</script>").unwrap() + start;
    let data: serde_json::Value = serde_json::from_str(&html[start..end]).unwrap();
    let presses = data["presses"].as_array().unwrap();
    assert_eq!(presses.len(), 2);
    assert_eq!(presses[0]["id"], "subject4");
    assert_eq!(presses[1]["completed"], false, "subject 5 did not complete");
    assert_eq!(presses[0]["apparatus"], "parallel-bars");
    assert_ne!(presses[0]["color"], presses[1]["color"]);
    for p in presses {
        for kind in ["film", "simulation"] {
            let series = &p[kind];
            let t = series["t"].as_array().unwrap();
            assert!(
                t.len() > 50 && t.len() <= 200,
                "{kind}: {} samples",
                t.len()
            );
            assert_eq!(t[0], 0.0, "time from IP");
            for key in ["sx", "sy", "hx", "ay", "S", "H", "W", "T", "cmx"] {
                assert_eq!(series[key].as_array().unwrap().len(), t.len(), "{key}");
            }
            let fp = series["fp"].as_f64().unwrap();
            assert!((t.last().unwrap().as_f64().unwrap() - fp).abs() < 1e-9);
            let ghjf = series["ghjf"].as_f64().unwrap();
            assert!(ghjf > 0.5 && ghjf < fp, "GHJF at {ghjf} s of {fp} s");
            assert!(
                t.iter().any(|v| v.as_f64() == Some(ghjf)),
                "a sample at GHJF"
            );
        }
        // The simulation keeps its CM exactly over the wrist: zeros, not round-off residue.
        let sim_cm_x = p["simulation"]["cmx"].as_array().unwrap();
        assert!(
            sim_cm_x.iter().all(|v| v.as_f64() == Some(0.0)),
            "{sim_cm_x:?}"
        );
        // The readout's labels and units come from timeseries.csv's columns.
        assert_eq!(data["readout"][4]["label"], "Whole-body CM x");
        assert_eq!(data["readout"][4]["unit"], "cm");
        // The arms: the shoulder sits an arm's length (about 0.5-0.7 m) from the wrist.
        let (sx, sy) = (&p["film"]["sx"], &p["film"]["sy"]);
        let arm = sx[0].as_f64().unwrap().hypot(sy[0].as_f64().unwrap());
        assert!((0.4..0.8).contains(&arm), "arm {arm} m");
    }
}
