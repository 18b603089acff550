//! The app: its parts, and the frame that steps the world and lays out the panels.
//!
//! The state is in parts with one job each: the [`Editor`] (the document and the tools), the
//! [`RunControl`] (the simulation, the robots' controllers, remote robots, the script), the
//! [`Files`] (opening and saving, and the prompts before lost work), the [`ViewState`] (what is
//! shown), the [`Status`] line and the [`FrameClock`]. Each panel is
//! handed the parts it shows; what it asks of the others it returns, and the app carries it out
//! here, so that no part and no panel needs the whole app.

use crate::doc::Selection;
use crate::editor::Editor;
use crate::files::{Effect, FileRequest, Files, Guarded};
use crate::frames::{FrameClock, FrameWork};
use crate::live_drag;
use crate::naming;
use crate::options::Options;
use crate::paint::ViewTransform;
#[cfg(not(target_arch = "wasm32"))]
use crate::panels::remote_robots;
use crate::panels::simbar::{self, RunCommand};
use crate::panels::{
    controller, inspector, neural, plots, prompt, robots, toolbar, view_menu, world,
};
use crate::run_control::RunControl;
use crate::shortcuts::{self, KeyAction};
use crate::sim::RunState;
use crate::status::Status;
use crate::view_state::{RightTab, ViewState};
use egui::{Color32, Pos2};
use sinar_world::{StartPose, Vec2};
use std::time::Duration;

/// The whole app.
pub struct SinarApp {
    /// The document and its editing.
    pub editor: Editor,
    /// The simulation, the robots' set-ups and who drives them.
    pub run: RunControl,
    /// Opening and saving, the prompts, the recent files.
    pub files: Files,
    /// What is shown: selection, camera, trails, panels.
    pub view: ViewState,
    /// The status line.
    pub status: Status,
    /// Frame times and the timed exit.
    pub frames: FrameClock,
}

impl SinarApp {
    /// The app as the command line's `options` ask (a file opened, a script loaded, the run started...).
    pub fn new(options: Options) -> Self {
        let frames = FrameClock::new(&options);
        let mut status = Status::default();
        let editor = Editor::new(options.environment.as_deref(), &mut status);
        // A timed run closes itself without asking.
        let unattended = options.exit_after.is_some() || options.measure_fps.is_some();
        let mut app = Self {
            editor,
            run: RunControl::new(&options),
            files: Files::new(options.recent_files.clone(), unattended),
            view: ViewState::default(),
            status,
            frames,
        };
        app.sync_configs();
        app.select_problem_robot();
        if let Some(p) = &app.editor.doc.path
            && let Err(e) = app.files.recent.add(p)
        {
            app.status.fail(e);
        }
        #[cfg(not(target_arch = "wasm32"))]
        if let Some(addr) = &options.listen {
            app.run.remote.address = addr.clone();
            if let Err(e) = app.run.remote.listen(addr, &mut app.status) {
                app.status.fail(e);
            }
        }
        if let Some(p) = &options.script {
            app.run.load_script(p, &mut app.editor.doc, &mut app.status);
        }
        if options.run || options.measure_fps.is_some() {
            app.start();
        }
        app
    }

    /// The robots' controller set-ups follow the document's robots.
    fn sync_configs(&mut self) {
        self.run
            .sync_configs(&self.editor.doc, &mut self.view.selected_robot);
    }

    /// Builds the simulation if there is none, and runs it.
    pub fn start(&mut self) {
        if !self.document_ready() {
            return;
        }
        self.leave_editing();
        let doc = &mut self.editor.doc;
        self.run
            .start(doc, &mut self.view.selected_robot, &mut self.status);
    }

    /// Builds the simulation if there is none, and makes one iteration.
    pub fn step(&mut self) {
        if !self.document_ready() {
            return;
        }
        self.leave_editing();
        let doc = &mut self.editor.doc;
        self.run
            .step(doc, &mut self.view.selected_robot, &mut self.status);
    }

    /// Whether a run can be built from the document (or there is one, or a script builds it);
    /// if not, the status says why, by the names of the objects and robots at fault (ringed
    /// in the view), citing no file line: the text checked is the editor's.
    fn document_ready(&mut self) -> bool {
        if self.run.sim.is_some() || self.run.script.is_some() {
            return true;
        }
        match naming::document_problem(&self.editor.doc) {
            None => true,
            Some(problem) => {
                let text = format!("cannot start: {}", problem.text);
                self.status.fail_about(text, problem.subjects);
                false
            }
        }
    }

    /// A simulation is about to be built: the editor's gesture under way is dropped.
    fn leave_editing(&mut self) {
        if self.run.sim.is_none() {
            self.editor.cancel_gesture();
        }
    }

    fn command(&mut self, command: RunCommand) {
        match command {
            RunCommand::Start => self.start(),
            RunCommand::Pause => self.run.pause(),
            RunCommand::Step => self.step(),
            RunCommand::Finish => self.run.finish(),
            RunCommand::Reset => {
                let (editor, run) = (&mut self.editor, &mut self.run);
                let effect = self
                    .files
                    .guard(Guarded::Reset, editor, run, &mut self.status);
                self.carry_out(effect);
            }
        }
    }

    /// What is left to do once a file request or a prompt went through.
    fn carry_out(&mut self, effect: Option<Effect>) {
        match effect {
            Some(Effect::Opened) => {
                self.sync_configs();
                self.select_problem_robot();
            }
            Some(Effect::Reset) => {
                let doc = &mut self.editor.doc;
                self.run.reset(doc, &mut self.view.selected_robot);
            }
            Some(Effect::Close) | None => {}
        }
    }

    /// A robot at fault in the document just opened is the one looked at.
    fn select_problem_robot(&mut self) {
        if let Some(Selection::Start(i)) = self.editor.selection {
            self.view.selected_robot = i;
        }
    }

    /// Closing the window asks first when it would lose work (the close is cancelled until
    /// the prompt is answered); a close the prompt agreed to is sent.
    fn guard_close(&mut self, ctx: &egui::Context) {
        if ctx.input(|i| i.viewport().close_requested()) && !self.files.close_confirmed {
            let (editor, run) = (&mut self.editor, &mut self.run);
            let effect = self
                .files
                .guard(Guarded::Close, editor, run, &mut self.status);
            if effect.is_none() {
                ctx.send_viewport_cmd(egui::ViewportCommand::CancelClose);
            }
        }
        if self.files.take_close() {
            ctx.send_viewport_cmd(egui::ViewportCommand::Close);
        }
    }

    /// The prompt, while one waits for an answer.
    fn prompt(&mut self, ctx: &egui::Context) {
        let Some(question) = &self.files.prompt else {
            return;
        };
        if let Some(answer) = prompt::show(ctx, question, self.editor.doc.name()) {
            let (editor, run) = (&mut self.editor, &mut self.run);
            let effect = self.files.answer(answer, editor, run, &mut self.status);
            self.carry_out(effect);
        }
    }

    /// What the keys of [`shortcuts`] ask for.
    fn keys(&mut self, ctx: &egui::Context) {
        for action in shortcuts::pressed(ctx) {
            match action {
                KeyAction::Open => self.file_request(FileRequest::OpenDialog),
                KeyAction::Save => self.file_request(FileRequest::Save),
                KeyAction::StartPause => match self.run.state() {
                    Some(RunState::Running) => self.run.pause(),
                    Some(RunState::Finished) => {}
                    _ => self.start(),
                },
                KeyAction::Step => {
                    if self.run.state() != Some(RunState::Finished) {
                        self.step();
                    }
                }
                KeyAction::Fit => self.view.camera.fit(),
                KeyAction::Follow => self.toggle_follow(),
                KeyAction::ZoomIn => self.zoom_by(shortcuts::ZOOM_STEP),
                KeyAction::ZoomOut => self.zoom_by(1.0 / shortcuts::ZOOM_STEP),
                KeyAction::Trails => self.view.trails.shown = !self.view.trails.shown,
            }
        }
    }

    /// The room: the run's, or the document's while editing.
    fn room(&self) -> [f64; 2] {
        match &self.run.sim {
            Some(sim) => sim.world().size(),
            None => self.editor.doc.size,
        }
    }

    /// Where robot `i` is: in the run, or its start pose while editing.
    fn robot_position(&self, i: usize) -> Option<Vec2> {
        match &self.run.sim {
            Some(sim) => sim.world().robots().get(i).map(|r| r.pose.position()),
            None => self.editor.doc.starts.get(i).map(|s| Vec2::new(s.x, s.y)),
        }
    }

    /// The robots' names: their start poses' (a script's phases pick their own starts, so
    /// there robots go by number).
    fn robot_names(&self) -> &[StartPose] {
        match &self.run.script {
            Some(_) => &[],
            None => &self.editor.doc.starts,
        }
    }

    fn zoom_by(&mut self, factor: f32) {
        let (rect, room) = (self.view.world_rect, self.room());
        if rect.is_positive() {
            self.view.camera.zoom_centre(rect, room, factor);
        }
    }

    /// Follows the selected robot (from a close look: three times the fitted size at least),
    /// or stops following.
    pub fn toggle_follow(&mut self) {
        let camera = &mut self.view.camera;
        camera.follow = !camera.follow;
        if camera.follow {
            camera.zoom = camera.zoom.max(3.0);
            let robot = self.robot_position(self.view.selected_robot);
            self.view.camera.centre = robot.or(self.view.camera.centre);
        }
    }

    /// The trails as `--frame-stats` reports them: the length kept, the run's iteration, the
    /// trail points and contact marks held.
    pub fn trails_summary(&self) -> String {
        let length = view_menu::trail_length_label(self.view.trails.length);
        let Some(sim) = &self.run.sim else {
            return format!("{length}; no run");
        };
        let points: usize = sim.robots.iter().map(|r| r.trail.len()).sum();
        let marks: usize = sim.robots.iter().map(|r| r.marks.len()).sum();
        format!(
            "{length}; at iteration {}: {points} trail points, {marks} contact marks",
            sim.iteration()
        )
    }

    /// Builds the whole UI into `ui` (the eframe app and the tests call this).
    pub fn show(&mut self, ui: &mut egui::Ui) {
        let dt = self.frames.begin();
        let zoom_before = self.view.camera.zoom;
        let now = ui.input(|i| i.time);
        self.status.tick(now);
        // While the prompt waits, the keys are its own (Escape cancels it) and reach nothing else.
        let asking = self.files.prompt.is_some();
        if !asking {
            self.keys(ui.ctx());
        }
        if let Some(sim) = &mut self.run.sim {
            sim.trail_length = self.view.trails.length.at(sim.iteration());
        }
        let running = self.run.is_running();
        let iterations = self.step_world(ui.ctx(), dt);
        let editing = self.run.sim.is_none();
        if !asking && self.editor.keyboard(ui.ctx(), editing) {
            self.sync_configs();
        }
        self.guard_close(ui.ctx());
        self.panels(ui);
        self.prompt(ui.ctx());
        let running_now = self.run.is_running();
        if running_now {
            self.run.request_repaint(ui.ctx());
        }
        if let Some(left) = self.status.line_left(now) {
            ui.ctx()
                .request_repaint_after(Duration::from_secs_f64(left + 0.05));
        }
        let stepping = self
            .run
            .sim
            .as_ref()
            .map_or(Duration::ZERO, |s| s.last_advance);
        let frame = FrameWork {
            iterations,
            running: running && running_now,
            view_moving: self.view.camera.zoom != zoom_before || self.view.layer.is_redrawing(),
            stepping,
        };
        self.frames.end(ui.ctx(), frame, self.editor.doc.name());
        if let Some(progress) = self.frames.take_progress() {
            eprintln!("frame stats: {progress}; trails: {}", self.trails_summary());
        }
    }

    /// Answers remote controllers and steps the world ahead of the display; the iterations
    /// made.
    #[cfg_attr(target_arch = "wasm32", allow(unused_variables))]
    fn step_world(&mut self, ctx: &egui::Context, dt: f64) -> u64 {
        let doc = &mut self.editor.doc;
        #[cfg(not(target_arch = "wasm32"))]
        {
            let selected = &mut self.view.selected_robot;
            self.run
                .answer_remote_hellos(ctx, doc, selected, &mut self.status);
        }
        let iterations = self.run.advance(dt);
        if iterations > 0 {
            self.run.after_iterations(doc, &mut self.status);
        }
        iterations
    }

    fn panels(&mut self, ui: &mut egui::Ui) {
        // Panels are not filled: the window is cleared to the panel colour (see
        // `eframe::App::clear_color` below), and a software rasteriser pays for every pixel
        // painted, so a fill per panel would paint the whole window once more each frame.
        let bare = egui::Frame::side_top_panel(ui.style()).fill(Color32::TRANSPARENT);
        let window = ui.max_rect().size();
        let (left, right, plots_shown) = self.view.panels.shown(window, plots::PANEL_HEIGHT);
        egui::Panel::top("toolbar")
            .frame(bare)
            .show(ui, |ui| self.toolbar(ui));
        egui::Panel::top("simbar")
            .frame(bare)
            .show(ui, |ui| self.simbar(ui));
        if left {
            egui::Panel::left("inspector")
                .frame(bare)
                .default_size(crate::view_state::LEFT_WIDTH)
                .show(ui, |ui| {
                    side_panel_scroll().show(ui, |ui| self.inspector(ui));
                });
        }
        if right {
            egui::Panel::right("controller")
                .frame(bare)
                .default_size(crate::view_state::RIGHT_WIDTH)
                .show(ui, |ui| self.right_panel(ui));
        }
        if plots_shown {
            egui::Panel::bottom("plots")
                .frame(bare)
                .exact_size(plots::PANEL_HEIGHT)
                .resizable(false)
                .show(ui, |ui| {
                    plots::show(ui, self.run.sim.as_ref(), self.view.selected_robot)
                });
        }
        egui::CentralPanel::default()
            .frame(egui::Frame::central_panel(ui.style()).fill(Color32::TRANSPARENT))
            .show(ui, |ui| self.world_view(ui));
    }

    fn toolbar(&mut self, ui: &mut egui::Ui) {
        let editing = self.run.sim.is_none();
        let recent = self.files.recent.paths();
        let mut request = view_menu::ViewRequest::default();
        let view = &mut self.view;
        let end = |ui: &mut egui::Ui| request = view_menu::show(ui, view);
        let outcome = toolbar::show(ui, &mut self.editor, editing, recent, end);
        self.view_request(request);
        if let Some(file) = outcome.file {
            self.file_request(file);
        }
        if outcome.robots_changed {
            self.sync_configs();
        }
        if self.files.take_focus_file_box() {
            ui.memory_mut(|m| m.request_focus(toolbar::file_box_id()));
        }
    }

    /// What the file menu, the file box or a key asked of the files.
    pub fn file_request(&mut self, request: FileRequest) {
        let (editor, run) = (&mut self.editor, &mut self.run);
        let effect = self.files.request(request, editor, run, &mut self.status);
        self.carry_out(effect);
    }

    /// What the View menu asked for.
    fn view_request(&mut self, request: view_menu::ViewRequest) {
        if request.clear_trails
            && let Some(sim) = &mut self.run.sim
        {
            sim.robots.iter_mut().for_each(|r| r.clear_trail());
        }
        if request.fit {
            self.view.camera.fit();
        }
        if request.toggle_follow {
            self.toggle_follow();
        }
    }

    fn simbar(&mut self, ui: &mut egui::Ui) {
        ui.horizontal_wrapped(|ui| {
            ui.spacing_mut().item_spacing.x = 5.0;
            if let Some(command) = simbar::buttons(ui, self.run.state()) {
                self.command(command);
            }
            ui.separator();
            simbar::pace(ui, &mut self.run);
            simbar::script_phase(ui, &self.run);
        });
        // Paused or editing, the app redraws only on input: a rate then says nothing.
        let shown = self.view.show_frame_rate && self.run.is_running();
        let frame_rate = shown.then(|| {
            let (fps, ms) = (self.frames.stats.fps(), self.frames.last_work_ms());
            format!("{fps:.0} fps, {ms:.1} ms/frame")
        });
        simbar::counters(ui, &self.run, self.robot_names(), frame_rate);
        simbar::status_line(ui, &mut self.status);
    }

    fn inspector(&mut self, ui: &mut egui::Ui) {
        let editing = self.run.sim.is_none();
        if inspector::environment(ui, &mut self.editor, editing) {
            self.sync_configs();
        }
        ui.separator();
        if let Some(sim) = &self.run.sim {
            let names = match &self.run.script {
                Some(_) => &[][..],
                None => &self.editor.doc.starts,
            };
            robots::section(ui, sim, names, &mut self.view.selected_robot);
            ui.separator();
        }
        // A page has neither the folders a script names its environments by nor sockets to
        // listen on: no script box and no remote robots there (docs/gui.md, "In the browser").
        #[cfg(not(target_arch = "wasm32"))]
        {
            if let Some(script) = inspector::script(ui, &mut self.run) {
                let (editor, run) = (&mut self.editor, &mut self.run);
                let action = Guarded::LoadScript(script);
                let effect = self.files.guard(action, editor, run, &mut self.status);
                self.carry_out(effect);
            }
            ui.separator();
            let robots = self.run.robot_count(&self.editor.doc);
            let selected = &mut self.view.selected_robot;
            remote_robots::section(ui, &mut self.run, robots, selected, &mut self.status);
        }
    }

    fn right_panel(&mut self, ui: &mut egui::Ui) {
        ui.horizontal(|ui| {
            let tab = &mut self.view.right_tab;
            ui.selectable_value(tab, RightTab::Controller, "Controller");
            ui.selectable_value(tab, RightTab::Neural, "Neural views");
        });
        ui.separator();
        let tab = self.view.right_tab;
        side_panel_scroll().show(ui, |ui| match tab {
            RightTab::Controller => {
                let robots = self.run.robot_count(&self.editor.doc);
                let selected = &mut self.view.selected_robot;
                controller::show(ui, &mut self.run, robots, selected, &mut self.status);
            }
            RightTab::Neural => neural::show(ui, self.run.sim.as_ref(), self.view.selected_robot),
        });
    }

    fn world_view(&mut self, ui: &mut egui::Ui) {
        let room = self.room();
        // A zoom and pan chosen for another room would show the new one off centre.
        if self
            .view
            .room
            .replace(room)
            .is_some_and(|before| before != room)
        {
            self.view.camera.fit();
        }
        let camera_follows = self.view.camera.follow;
        let followed = camera_follows
            .then(|| self.robot_position(self.view.selected_robot))
            .flatten();
        let (editor, run) = (&self.editor, &self.run);
        let grabs = |t: &ViewTransform, p: Pos2| match &run.sim {
            Some(sim) => live_drag::grabs(sim.world(), t.to_world(p)),
            None => world::editor_grabs(editor, t, p),
        };
        let view = &mut self.view;
        let canvas = world::Canvas::new(ui, room, &mut view.camera, followed, grabs);
        view.transform = canvas.transform;
        view.world_rect = canvas.response.rect;
        // A pan has the pointer: the tools leave it alone.
        let panning = view.camera.is_panning();
        let t = &canvas.transform;
        let subjects = &self.status.subjects;
        match &mut self.run.sim {
            Some(sim) => {
                if view.trails.shown {
                    canvas.paint_trails(ui.ctx(), &mut view.layer, sim);
                } else {
                    canvas.paint_floor();
                }
                canvas.paint_walls();
                canvas.paint_run(sim, view.selected_robot, view.show_rays);
                canvas.paint_run_highlights(sim, subjects);
                if !panning {
                    let names = match &self.run.script {
                        Some(_) => &[][..],
                        None => &self.editor.doc.starts,
                    };
                    let drag = &mut view.live_drag;
                    let selected = &mut view.selected_robot;
                    let status = &mut self.status;
                    live_drag::interact(drag, &canvas.response, t, sim, selected, names, status);
                }
            }
            None => {
                let editor = &mut self.editor;
                canvas.paint_floor();
                canvas.paint_walls();
                if editor.snap {
                    canvas.paint_grid(editor.grid);
                }
                let radius = editor.robot_radius().max(3.0);
                let run = &self.run;
                let waiting = |i| run.remote_connection(i);
                canvas.paint_document(&editor.doc, radius, view.selected_robot, waiting);
                let problem = naming::document_problem(&editor.doc);
                let problem_subjects = problem.map(|p| p.subjects).unwrap_or_default();
                let all = problem_subjects.iter().chain(subjects);
                canvas.paint_document_highlights(&editor.doc, radius, all);
                editor.paint_overlay(&canvas.painter, t);
                let selected = &mut view.selected_robot;
                if !panning && editor.interact(&canvas.response, &canvas.painter, t, selected) {
                    self.sync_configs();
                }
            }
        }
        canvas.paint_camera_note(&self.view.camera);
    }
}

/// A side panel's contents: scrolled both ways within the panel's width, so that a wide line
/// (a message, a bound marked in the parameter tree) scrolls rather than widening the panel
/// and moving the world view. The width is the user's, by the panel's edge.
fn side_panel_scroll() -> egui::ScrollArea {
    egui::ScrollArea::both().auto_shrink([false, true])
}

impl eframe::App for SinarApp {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        self.show(ui);
    }

    /// The panels' colour: the panels themselves are not filled (see [`SinarApp::show`]).
    fn clear_color(&self, visuals: &egui::Visuals) -> [f32; 4] {
        visuals.panel_fill.to_normalized_gamma_f32()
    }

    fn on_exit(&mut self, _gl: Option<&eframe::glow::Context>) {
        self.frames.print_on_exit(&self.trails_summary());
    }
}
