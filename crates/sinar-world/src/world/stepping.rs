//! One iteration's changes: the robots' turns and moves, their contacts and the targets they
//! touch, the moving objects, and the targets that come back.

use super::*;

impl World {
    /// Registers a contact for `robot` unless it already has one this iteration (first wins).
    /// Returns whether it was registered.
    pub(super) fn register_contact(
        &mut self,
        robot: usize,
        kind: ContactKind,
        bearing_deg: f64,
        object: ObjectRef,
    ) -> bool {
        if self.frames[robot].contact.is_some() {
            return false;
        }
        let sensor = sensor_for_bearing(bearing_deg, self.params.rays, self.params.fov_deg);
        self.frames[robot].contact = Some(Contact { kind, sensor });
        let p = self.robots[robot].pose;
        self.events.push(Event {
            iteration: self.iteration,
            robot,
            kind: match kind {
                ContactKind::Repulsive => EventKind::RepulsiveContact { sensor },
                ContactKind::Attractive => EventKind::AttractiveContact { sensor },
            },
            object,
            position: (p.x, p.y),
        });
        true
    }

    /// Robot `robot` touches body `b` at `bearing_deg` from its heading: the contact of the
    /// body's class, and, when it is a target and the robot had no contact yet this iteration,
    /// a touch towards its capture.
    pub(super) fn touch_body(&mut self, robot: usize, b: usize, bearing_deg: f64) {
        let attractive = self.bodies[b].class == ObjectClass::Attractive;
        let kind = if attractive {
            ContactKind::Attractive
        } else {
            ContactKind::Repulsive
        };
        if self.register_contact(robot, kind, bearing_deg, body_ref(b, self.n_objects))
            && attractive
        {
            self.touch_target(robot, b);
        }
    }

    /// Counts a touch of body `b` by `robot` and handles a capture. A target captured earlier in
    /// the same step is still in place until the robots have sensed
    /// ([`TargetRemoval::AfterFrame`]): it blocks and registers contacts, but its touches no
    /// longer count.
    pub(super) fn touch_target(&mut self, robot: usize, b: usize) {
        if self.scratch.captured.contains(&b) {
            return;
        }
        if targets::touch(&mut self.bodies, b) {
            match self.target_removal {
                TargetRemoval::BeforeFrame => targets::remove(&mut self.bodies, b),
                TargetRemoval::AfterFrame => self.scratch.captured.push(b),
            }
            let p = self.robots[robot].pose;
            self.events.push(Event {
                iteration: self.iteration,
                robot,
                kind: EventKind::Capture,
                object: body_ref(b, self.n_objects),
                position: (p.x, p.y),
            });
        }
    }

    /// Rebuilds the grid of robot centres for this step's motion, when there are enough robots
    /// for it to pay (`robot_cells.rs`).
    pub(super) fn sort_robots_into_cells(&mut self) {
        self.scratch.motion_reach = None;
        let max_speed = self.params.max_speed;
        if self.robots.len() < self.min_robots_for_cells || !max_speed.is_finite() {
            return;
        }
        let widest = self.robots.iter().map(|r| r.radius).fold(0.0, f64::max);
        let robots = &self.robots;
        self.scratch.motion_cells.rebuild(
            robots.len(),
            |i| robots[i].pose.position(),
            2.0 * widest + max_speed + 2.0,
        );
        // `deepest_overlap`'s broad phase for the widest robot, plus the motion of the phase.
        self.scratch.motion_reach =
            Some(widest + CONTACT_EPS + 1.0 + max_speed * (1.0 + 1e-9) + 1e-9);
    }

    /// Lists in `near_motion` the robots a disc at `centre` moving in this step's motion phase
    /// could touch; `false` (test every robot) without the grid. Every robot moves at most
    /// `max_speed` in the phase, so the query around the centres at its start is widened by
    /// that much (in `motion_reach`).
    pub(super) fn find_robots_near_motion(&mut self, centre: Vec2, radius: f64) -> bool {
        let Scratch {
            motion_cells,
            motion_reach,
            near_motion,
            ..
        } = &mut self.scratch;
        let Some(extra) = *motion_reach else {
            return false;
        };
        motion_cells.near(centre, radius + extra, near_motion);
        true
    }

    pub(super) fn move_robot(&mut self, i: usize, command: MotorCommand) {
        let mut turn = if command.direction_deg.is_finite() {
            command.direction_deg
        } else {
            0.0
        };
        if let Some(m) = self.params.max_turn_deg {
            turn = turn.clamp(-m, m);
        }
        let dv = if command.velocity_delta.is_finite() {
            command.velocity_delta
        } else {
            0.0
        };
        let robot = &mut self.robots[i];
        robot.pose.heading_deg = (robot.pose.heading_deg + turn).rem_euclid(360.0);
        robot.speed = (robot.speed + dv).clamp(0.0, self.params.max_speed);
        if robot.speed == 0.0 {
            return;
        }
        let heading = robot.pose.heading_deg;
        let from = robot.pose.position();
        let attempted = from + Vec2::from_angle_deg(heading) * robot.speed;
        let radius = robot.radius;
        let near = self
            .find_robots_near_motion(attempted, radius)
            .then_some(&self.scratch.near_motion[..]);
        let blocker = deepest_overlap(&self.bodies, &self.robots, near, Some(i), attempted, radius);
        let Some(blocker) = blocker else {
            let robot = &mut self.robots[i];
            robot.pose.x = attempted.x;
            robot.pose.y = attempted.y;
            return;
        };
        // Blocked: the robot stays where it is and feels the contact.
        match blocker {
            Blocker::Body(b) => {
                // The touched point is where the attempted disc meets the object; its bearing
                // is taken from where the robot stays, since that is where its contact sensors
                // are. From there a point that blocked a forward move is always in front
                // (|bearing| < 90°): a static object can never make a rear contact. Measured
                // from the attempted centre, a vertex passed at a grazing angle could read just
                // over 90° and leave the robot pressing forward with no reflex, for ever.
                let point = self.bodies[b].shape.closest_point(attempted);
                let bearing = normalize_deg((point - from).angle_deg() - heading);
                self.touch_body(i, b, bearing);
            }
            Blocker::Robot(j) => {
                let other = self.robots[j];
                let towards = other.pose.position() - attempted;
                let len = towards.length().max(f64::MIN_POSITIVE);
                let bearing = normalize_deg((other.pose.position() - from).angle_deg() - heading);
                self.register_contact(i, ContactKind::Repulsive, bearing, ObjectRef::Robot(j));
                // The robot that was run into feels it too.
                let point = attempted + towards * (radius / len);
                let bearing_j = normalize_deg(
                    (point - other.pose.position()).angle_deg() - other.pose.heading_deg,
                );
                self.register_contact(j, ContactKind::Repulsive, bearing_j, ObjectRef::Robot(i));
            }
        }
    }

    /// Each present moving object tries to translate by its velocity; a move that would overlap
    /// anything is not made, and the velocity reverses (bounce) or drops to zero. Robots it
    /// would have hit feel a contact.
    pub(super) fn move_objects(&mut self) {
        for b in 0..self.bodies.len() {
            let Some(motion) = self.bodies[b].motion else {
                continue;
            };
            if !self.bodies[b].is_present()
                || (motion.velocity[0] == 0.0 && motion.velocity[1] == 0.0)
            {
                continue;
            }
            let v = Vec2::new(motion.velocity[0], motion.velocity[1]);
            // Polygons are moved into a reused scratch shape so stepping does not allocate.
            let is_disc = !self.bodies[b].shape.is_polygon();
            let trial = if is_disc {
                let mut t = self.bodies[b].shape.clone();
                t.translate(v);
                t
            } else {
                let mut t = std::mem::replace(
                    &mut self.scratch.polygon,
                    Shape::Polygon {
                        vertices: Vec::new(),
                    },
                );
                self.bodies[b].shape.translated_into(v, &mut t);
                t
            };
            let trial_box = trial.aabb();
            let mut blocked = self.bodies.iter().enumerate().any(|(o, other)| {
                o != b
                    && other.is_present()
                    && other.aabb.overlaps(&trial_box, CONTACT_EPS)
                    && trial.gap(&other.shape) < CONTACT_EPS
            });
            for j in 0..self.robots.len() {
                let r = self.robots[j];
                if trial.disc_gap(r.pose.position(), r.radius) < CONTACT_EPS {
                    blocked = true;
                    let point = trial.closest_point(r.pose.position());
                    let bearing =
                        normalize_deg((point - r.pose.position()).angle_deg() - r.pose.heading_deg);
                    self.touch_body(j, b, bearing);
                }
            }
            if blocked {
                let m = self.bodies[b].motion.as_mut().expect("moving");
                m.velocity = if m.bounce {
                    [-m.velocity[0], -m.velocity[1]]
                } else {
                    [0.0, 0.0]
                };
                if !is_disc {
                    self.scratch.polygon = trial;
                }
            } else {
                let body = &mut self.bodies[b];
                let old = std::mem::replace(&mut body.shape, trial);
                body.aabb = trial_box;
                if !is_disc {
                    self.scratch.polygon = old;
                }
            }
        }
    }

    pub(super) fn reappear_waiting_targets(&mut self) {
        for body in &mut self.bodies {
            if body.presence == Presence::Waiting
                && self
                    .robots
                    .iter()
                    .all(|r| body.shape.disc_gap(r.pose.position(), r.radius) >= CONTACT_EPS)
            {
                body.presence = Presence::Present;
            }
        }
    }
}
