//! The log callback receives the library's warnings (own test binary: the
//! callback is process-wide).

use std::sync::{Arc, Mutex};

use mvfit::{AttachTerm, Fitter, FitterOptions, KeypointDesc, Layout, LayoutDesc, LogLevel, Model};

#[test]
fn unattached_landmark_warning_reaches_the_callback() {
    let got: Arc<Mutex<Vec<(LogLevel, String)>>> = Arc::default();
    let sink = got.clone();
    mvfit::set_log_callback(LogLevel::Warning, move |level, msg| sink.lock().unwrap().push((level, msg.to_string())))
        .unwrap();
    let desc = LayoutDesc {
        name: Some("tailed".into()),
        keypoints: vec![
            KeypointDesc { name: "pelvis".into(), weight: 1.0, attach: vec![AttachTerm::joint(0)] },
            KeypointDesc { name: "tail".into(), weight: 1.0, attach: vec![AttachTerm::landmark("tail_tip")] },
        ],
        edges: vec![(0, 1)],
    };
    let model = Model::new_default().unwrap();
    let mut fitter = Fitter::new(&model, &FitterOptions::default()).unwrap();
    fitter.set_layout(&Layout::custom(&desc).unwrap()).unwrap();
    // A panicking callback must not unwind into C.
    mvfit::set_log_callback(LogLevel::Debug, |_, _| panic!("callback panic")).unwrap();
    fitter.set_layout(&Layout::custom(&desc).unwrap()).unwrap();
    mvfit::reset_log_callback().unwrap();

    let got = got.lock().unwrap();
    assert!(
        got.iter().any(|(l, m)| *l == LogLevel::Warning && m.contains("tail_tip")),
        "a warning names the missing landmark: {:?}",
        *got
    );
}
