//! What a frame costs, headless (egui_kittest, no GPU): the app's own work per frame, the
//! tessellation eframe would do next, and what a rasteriser would have to fill, after a long
//! run of the diverse environment. `cargo test -p sinar-gui --test frame_cost -- --nocapture`
//! prints the figures.

use egui::vec2;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use sinar_gui::SinarApp;
use sinar_gui::sim::{BUDGET_MAX, BUDGET_MIN, FRAME_TARGET, RunState};
use sinar_world::Vec2;
use std::time::{Duration, Instant};

mod common;
use common::{SIZE, diverse};

fn harness() -> Harness<'static, SinarApp> {
    common::harness(diverse())
}

/// Vertices, and the area the triangles cover in windows (what a rasteriser fills), of the
/// app's own primitives (kittest's frame around the whole UI, clipped to the screen, left out).
fn raster_load(prims: &[egui::ClippedPrimitive], screen: egui::Rect) -> (usize, f64) {
    let (mut vertices, mut area) = (0, 0.0);
    for p in prims {
        let egui::epaint::Primitive::Mesh(m) = &p.primitive else {
            continue;
        };
        if p.clip_rect == screen {
            continue;
        }
        vertices += m.vertices.len();
        for t in m.indices.chunks(3) {
            let [a, b, c] = [0, 1, 2].map(|k| m.vertices[t[k] as usize].pos);
            let bounds = egui::Rect::from_points(&[a, b, c]);
            let inside = bounds.intersect(p.clip_rect);
            if !inside.is_positive() || bounds.area() <= 0.0 {
                continue;
            }
            let full = ((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x)).abs() as f64 / 2.0;
            area += full * (inside.area() / bounds.area()) as f64;
        }
    }
    (vertices, area / (SIZE[0] * SIZE[1]) as f64)
}

/// The darkest layer pixel around `p` (3 × 3 pixels): a trajectory is one pixel wide and
/// anti-aliased, so it covers at least half of the pixel nearest to its centre line.
fn darkest(app: &SinarApp, p: Vec2) -> [u8; 4] {
    let px = 1.0 / app.view.transform.scale as f64;
    (-1..=1)
        .flat_map(|i| (-1..=1).map(move |j| (i, j)))
        .filter_map(|(i, j)| {
            app.view
                .layer
                .pixel_at(p + Vec2::new(i as f64 * px, j as f64 * px))
        })
        .min_by_key(|c| c[0])
        .unwrap()
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

#[test]
fn a_long_run_costs_no_more_per_frame_than_a_short_one() {
    let mut h = harness();
    // The whole run kept, the heaviest the layer gets (the default keeps less past 100,000).
    h.state_mut().view.trails.length = sinar_gui::view_state::TrailLength::WholeRun;
    h.step();
    h.get_by_label("Start").click();
    h.step();
    // 200,000 iterations, a frame drawn every 10,000: the trails reach their cap and are halved
    // between two frames; thousands of marks.
    let pre = Instant::now();
    let repaints = h.state().view.layer.full_repaints;
    for _ in 0..20 {
        let sim = h.state_mut().run.sim.as_mut().unwrap();
        let until = sim.world().iteration() + 10_000;
        while sim.world().iteration() < until {
            sim.step_once();
        }
        h.step();
    }
    let pre = pre.elapsed();
    let screen = egui::Rect::from_min_size(egui::Pos2::ZERO, vec2(SIZE[0], SIZE[1]));
    let (mut work, mut ui, mut tess, mut uploads) = (vec![], vec![], vec![], vec![]);
    let mut load = (0, 0.0);
    // The measured frames advance a fixed 500 iterations each, stepped here, with the app's own
    // stepping held at 0 iterations per second (still running): how much of the floor changes
    // per frame, and so what is uploaded, must not depend on how fast this machine steps.
    h.state_mut().run.speed_max = false;
    h.state_mut().run.speed_rate = 0.0;
    for _ in 0..30 {
        let sim = h.state_mut().run.sim.as_mut().unwrap();
        for _ in 0..500 {
            sim.step_once();
        }
        let t = Instant::now();
        h.step();
        let w = t.elapsed().as_secs_f64();
        let stepping = h
            .state()
            .run
            .sim
            .as_ref()
            .unwrap()
            .last_advance
            .as_secs_f64();
        work.push(w);
        ui.push(w - stepping);
        uploads.push(h.state().view.layer.uploaded_pixels as f64);
        let shapes = h.output().shapes.clone();
        let t = Instant::now();
        let prims = h.ctx.tessellate(shapes, h.ctx.pixels_per_point());
        tess.push(t.elapsed().as_secs_f64());
        load = raster_load(&prims, screen);
    }
    let app = h.state();
    let sim = app.run.sim.as_ref().unwrap();
    assert_eq!(sim.state, RunState::Running);
    let trail: usize = sim.robots.iter().map(|r| r.trail.len()).sum();
    let marks: usize = sim.robots.iter().map(|r| r.marks.len()).sum();
    let [lw, lh] = app.view.layer.size();
    let (ui_ms, tess_ms) = (median(&mut ui) * 1e3, median(&mut tess) * 1e3);
    let repainted = app.view.layer.full_repaints - repaints;
    // What a full repaint costs now (it happens on a resize): force one.
    let full = {
        h.state_mut().view.layer = Default::default();
        h.step();
        assert_eq!(h.state().view.layer.full_repaints, 1);
        h.state().view.layer.last_full_repaint
    };
    let app = h.state();
    let sim = app.run.sim.as_ref().unwrap();
    let upload = median(&mut uploads) / (lw * lh) as f64;
    eprintln!(
        "headless 1400x900 after {} iterations (pre-run in {pre:.1?}; {trail} trail points, {marks} marks): \
         app work median {:.1} ms of which UI {ui_ms:.1} ms (stepping budget {:?}); tessellation median {tess_ms:.2} ms; \
         {} vertices; triangles cover {:.2} windows; layer {lw}x{lh}, median upload {:.1}% of it per frame, a full repaint {full:.1?}; load average {}",
        sim.iteration(),
        median(&mut work) * 1e3,
        sim.budget,
        load.0,
        load.1,
        upload * 100.0,
        sinar_gui::measure::load_average(),
    );
    // Before the trail layer: ~300,000 vertices and 11 ms of tessellation after 100,000
    // iterations, and the room painted three times over.
    assert!(load.0 < 25_000, "{} vertices per frame", load.0);
    assert!(load.1 < 1.3, "the triangles cover {:.2} windows", load.1);
    assert!(tess_ms < 8.0, "tessellation {tess_ms:.1} ms");
    assert!(ui_ms < 30.0, "building the UI {ui_ms:.1} ms");
    // Incremental: no full repaint (not even when a trail is halved at its cap), and only
    // around what changed is uploaded (here 500 iterations a frame).
    assert!(
        sim.robots.iter().all(|r| r.trail_halvings >= 1),
        "the trails were halved"
    );
    assert_eq!(repainted, 0, "no full repaint");
    // The halved trails are still on the lines drawn.
    for r in &sim.robots {
        for p in r.trail.iter().step_by(97) {
            let c = darkest(app, Vec2::new(p[0] as f64, p[1] as f64));
            assert!(c[0] < 150, "trail pixel {c:?} at {p:?}");
        }
    }
    assert!(
        upload < 0.5,
        "median upload {:.0}% of the layer",
        upload * 100.0
    );
}

#[test]
fn the_layer_shows_the_trajectories_on_a_white_floor() {
    let mut h = harness();
    h.step();
    h.get_by_label("Start").click();
    for _ in 0..40 {
        h.step();
    }
    h.get_by_label("Pause").click();
    h.step();
    h.step();
    let app = h.state();
    let sim = app.run.sim.as_ref().unwrap();
    assert!(sim.robots[0].trail.len() > 10, "the robot went somewhere");
    // Every trail point is on the black line.
    let px = 1.0 / app.view.transform.scale as f64;
    for r in &sim.robots {
        for p in r.trail.iter().step_by(7) {
            let c = darkest(app, Vec2::new(p[0] as f64, p[1] as f64));
            assert!(c[0] < 150 && c[3] == 255, "trail pixel {c:?} at {p:?}");
        }
    }
    // Inside an obstacle (the hexagon at (145, 58)) no robot ever went: bare white floor.
    assert_eq!(
        app.view.layer.pixel_at(Vec2::new(145.0, 58.0)),
        Some([255, 255, 255, 255])
    );
    // A contact mark is a green or red ring around the robot's centre at the contact.
    let m = sim.robots[0]
        .marks
        .front()
        .expect("a contact within 40 frames");
    let r = ((1.2 * app.view.transform.scale).max(2.0) / app.view.transform.scale) as f64;
    let centre = Vec2::new(m.position[0] as f64, m.position[1] as f64);
    let ringed = (0..16).any(|k| {
        let on_ring = centre + Vec2::from_angle_deg(k as f64 * 22.5) * r;
        (-1..=1)
            .flat_map(|i| (-1..=1).map(move |j| (i, j)))
            .any(|(i, j)| {
                let c = app
                    .view
                    .layer
                    .pixel_at(on_ring + Vec2::new(i as f64 * px, j as f64 * px))
                    .unwrap()
                    .map(i32::from);
                if m.repulsive {
                    c[1] > c[0] + 60 && c[1] > c[2] + 60
                } else {
                    c[0] > c[1] + 60 && c[0] > c[2] + 60
                }
            })
    });
    assert!(
        ringed,
        "a {} ring at {centre:?}",
        if m.repulsive { "green" } else { "red" }
    );
}

#[test]
fn the_stepping_budget_yields_to_a_slow_display() {
    let mut app = SinarApp::new(diverse());
    app.start();
    let sim = app.run.sim.as_mut().unwrap();
    assert_eq!(sim.budget, BUDGET_MAX);
    // A display costing 30 ms a frame (software rendering): the world gets the minimum.
    for _ in 0..40 {
        sim.last_advance = sim.budget;
        sim.adapt_budget(sim.budget + Duration::from_millis(30));
    }
    assert!(
        sim.budget <= BUDGET_MIN + Duration::from_micros(100),
        "{:?}",
        sim.budget
    );
    // 15 ms: what is left of the target.
    for _ in 0..40 {
        sim.last_advance = sim.budget;
        sim.adapt_budget(sim.budget + Duration::from_millis(15));
    }
    let left = FRAME_TARGET - Duration::from_millis(15);
    assert!(
        sim.budget.abs_diff(left) < Duration::from_micros(200),
        "{:?}",
        sim.budget
    );
    // A fast display (5 ms): the full budget again.
    for _ in 0..40 {
        sim.last_advance = sim.budget;
        sim.adapt_budget(sim.budget + Duration::from_millis(5));
    }
    assert!(
        sim.budget >= BUDGET_MAX - Duration::from_micros(100),
        "{:?}",
        sim.budget
    );
}

#[test]
fn learning_curves_are_thinned_for_drawing() {
    use egui_plot::PlotPoint;
    let long: Vec<PlotPoint> = (0..100_000)
        .map(|i| PlotPoint::new(i as f64, (i / 3) as f64))
        .collect();
    let thin = sinar_gui::panels::plots::decimate(&long, 1024);
    assert!(thin.len() <= 1025, "{}", thin.len());
    assert_eq!(thin.first(), long.first());
    assert_eq!(thin.last(), long.last());
    assert!(thin.windows(2).all(|w| w[0].x < w[1].x));
    let short = &long[..500];
    assert_eq!(
        sinar_gui::panels::plots::decimate(short, 1024),
        short.to_vec()
    );
}

/// Trails as 2,000,000 iterations leave them with the whole run kept: every robot's at its cap
/// of 30,000 points (a walk about the room), and 20,000 contact marks. A point is kept every
/// 1.5 units moved and the trail halved at its cap: at 0.28 units an iteration, 2,000,000
/// iterations are 560,000 units, 373,000 points, so four halvings, a point every 24 units.
fn long_histories(app: &mut SinarApp) {
    let sim = app.run.sim.as_mut().unwrap();
    let [w, h] = sim.world().size();
    let mut seed = 12345u64;
    let mut random = move || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (seed >> 33) as f32 / (1u64 << 31) as f32
    };
    for robot in &mut sim.robots {
        let mut p = [w as f32 / 2.0, h as f32 / 2.0];
        let mut heading = 0.0f32;
        robot.trail.clear();
        robot.trail_iterations.clear();
        robot.marks.clear();
        for k in 0..30_000u64 {
            // A meander that bounces off the walls, so that it covers the room evenly.
            heading += (random() - 0.5) * 0.8;
            let (mut dx, mut dy) = (24.0 * heading.cos(), 24.0 * heading.sin());
            if !(5.0..=w as f32 - 5.0).contains(&(p[0] + dx)) {
                dx = -dx;
                heading = std::f32::consts::PI - heading;
            }
            if !(5.0..=h as f32 - 5.0).contains(&(p[1] + dy)) {
                dy = -dy;
                heading = -heading;
            }
            p = [p[0] + dx, p[1] + dy];
            robot.trail.push(p);
            robot.trail_iterations.push(k * 66);
            if k % 3 == 0 && robot.marks.len() < 20_000 {
                robot.marks.push_back(sinar_gui::robot_history::Mark {
                    position: p,
                    repulsive: random() < 0.7,
                    iteration: k * 66,
                });
            }
        }
        robot.marks_pushed = 2 * robot.marks.len() as u64;
        robot.trail_generation += 1;
    }
}

#[test]
fn zooming_a_long_run_redraws_the_layer_a_budget_a_frame() {
    use sinar_gui::layer::REDRAW_PIXELS_PER_FRAME;
    let mut h = harness();
    h.state_mut().view.trails.length = sinar_gui::view_state::TrailLength::WholeRun;
    h.step();
    h.get_by_label("Step").click();
    h.step();
    h.step();
    long_histories(h.state_mut());
    let mut frames = 0;
    while frames < 200 && (frames == 0 || h.state().view.layer.is_redrawing()) {
        h.step();
        frames += 1;
    }
    assert!(
        !h.state().view.layer.is_redrawing(),
        "drawn in {frames} frames"
    );
    // One rasterised pixel more than a segment or a mark can cover: the budget's overshoot.
    let bound = REDRAW_PIXELS_PER_FRAME + 20_000;
    let centre = h.state().view.world_rect.center();
    let mut most = 0;
    // The app's work in the slowest frame of the gesture, printed for docs/gui.md and never
    // asserted (it depends on the machine): the pixel budget above is the check.
    let mut slowest = std::time::Duration::ZERO;
    let mut timed_step = |h: &mut Harness<'static, SinarApp>| {
        let start = std::time::Instant::now();
        h.step();
        slowest = slowest.max(start.elapsed());
    };
    // A zoom of six wheel notches about the room's centre (to about ten times the fitted
    // size, where a whole redraw looks at millions of pixels), then the view at rest.
    h.hover_at(centre);
    h.step();
    for _ in 0..6 {
        h.event(egui::Event::MouseWheel {
            unit: egui::MouseWheelUnit::Point,
            delta: vec2(0.0, 100.0),
            phase: egui::TouchPhase::Move,
            source: egui::MouseWheelSource::Wheel,
            modifiers: egui::Modifiers::NONE,
        });
        for _ in 0..3 {
            timed_step(&mut h);
            most = most.max(h.state().view.layer.rasterised_pixels);
        }
    }
    assert!(h.state().view.camera.zoom > 8.0, "zoomed in");
    let mut settled = 0;
    while settled < 200 && h.state().view.layer.is_redrawing() {
        timed_step(&mut h);
        most = most.max(h.state().view.layer.rasterised_pixels);
        settled += 1;
    }
    assert!(most <= bound, "a frame rasterised {most} pixels");
    // Sharp again within half a second at 60 redraws a second. A segment costs the pixels
    // near it, not its bounding box: the long diagonals of a thinned trail seen this close
    // (a 24-unit segment is about 1,000 pixels long at ×11) would otherwise take a third of
    // the budget each, and the redraw some 150 frames.
    assert!(
        !h.state().view.layer.is_redrawing() && settled <= 30,
        "refined {settled} frames after the wheel"
    );
    eprintln!(
        "zoom ×{:.1} on 2 × 30,000 trail points and 2 × 20,000 marks: at most {most} pixels rasterised a frame, refined {settled} frames after the wheel; the slowest frame's app work {:.1} ms",
        h.state().view.camera.zoom,
        slowest.as_secs_f64() * 1e3
    );
    // The refined layer is of the new view: the trail is on its line there.
    let app = h.state();
    let sim = app.run.sim.as_ref().unwrap();
    let visible = app.view.world_rect;
    let on_screen = sim.robots[0].trail.iter().rev().find(|p| {
        let at = app
            .view
            .transform
            .to_screen(Vec2::new(p[0] as f64, p[1] as f64));
        visible.shrink(10.0).contains(at)
    });
    let p = on_screen.expect("a trail point in view");
    let c = darkest(app, Vec2::new(p[0] as f64, p[1] as f64));
    assert!(c[0] < 150, "trail pixel {c:?} at {p:?}");
}
