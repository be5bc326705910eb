"""``navigate``: drive the B21 to a stand pose around the kitchen's known tables.

Parameters: the start ``x, y, phi, v``, the goal pose ``x_g, y_g, phi_g`` (the base stops
there) and where the tables stand (``table_a_x, table_a_y, table_b_x, table_b_y``: in a plan,
bound from the belief by the binding spec's ``context``). The skill plans a collision-free path
(``hri_pipeline.navigation.PathPlanner``: around the tables, inside the room, arriving straight
along the goal heading), follows it (``PathFollower``: pure pursuit, turning in place where the
path turns away sharply, e.g. when leaving a table) and docks with goto_pose's controller, so it
ends as goto_pose ends (same tolerances). Touching a table is a ``collision``; a goal that no
path reaches (outside the room, at a table, cut off) is ``unreachable`` at once, without moving.

The feature space that predicts its duration (``hri_pipeline.features.PathFeatures``) runs the
same planner, so the duration model sees every detour.
"""

from __future__ import annotations

from typing import Mapping

import numpy as np

from hri_pipeline.navigation import PathPlanner
from hri_pipeline.sim.kitchen import KitchenWorld
from hri_pipeline.skills.base import FAILURE_COLLISION, FAILURE_UNREACHABLE, Outcome, check_params
from hri_pipeline.skills.goto_pose import GotoPose, run_pose_episode
from hri_pipeline.skills.path_following import PathFollower, PursuitSettings

TABLES = ("table_a", "table_b")
TABLE_PARAMETERS = tuple(f"{table}_{axis}" for table in TABLES for axis in ("x", "y"))
NAVIGATE_PARAMETERS = ("x", "y", "phi", "v", "x_g", "y_g", "phi_g") + TABLE_PARAMETERS


class Navigate:
    """Path planning around the tables, pure pursuit along the path, goto_pose docking."""

    name = "navigate"
    parameter_names = NAVIGATE_PARAMETERS

    def __init__(
        self,
        planner: PathPlanner,
        goto_pose: GotoPose,
        pursuit: PursuitSettings = PursuitSettings(),
        timeout_s: float = 40.0,
    ) -> None:
        self.planner = planner
        self.timeout_s = float(timeout_s)
        self.follower = PathFollower(goto_pose.controller, pursuit)

    @staticmethod
    def tables(params: Mapping[str, float]) -> np.ndarray:
        """The ``(2, 2)`` table centres the parameters give."""
        return np.array([(params[f"{t}_x"], params[f"{t}_y"]) for t in TABLES], dtype=float)

    def check_context(self, params: Mapping[str, float]) -> None:
        """Raise ``LayoutError`` if the planner refuses the tables the parameters give."""
        self.planner.check_layout(self.tables(params), TABLES)

    def start_state(self, world: KitchenWorld) -> dict[str, float]:
        """The base state ``x, y, phi, v`` as the world is now."""
        return world.robot_state().as_dict()

    def reset_to(self, world: KitchenWorld, params: Mapping[str, float]) -> None:
        """The tables where the parameters say (cups parked), the base at the start."""
        check_params(self, params)
        world.reset_episode()
        world.prepare_goto_pose()
        for table, (x, y) in zip(TABLES, self.tables(params)):
            world.place_table(table, x, y)
        world.set_robot_state(params["x"], params["y"], params["phi"], params["v"])

    def start_is_valid(self, world: KitchenWorld) -> bool:
        """After ``reset_to``: a layout the planner works in, and a base inside the room that
        does not touch a table (random starts redraw others, see ``collection.draw_episode``)."""
        tables = np.array([world.table_position(t) for t in TABLES])
        s = world.robot_state()
        start = np.array([[s.x, s.y]])
        return (
            not self.planner.layout_problems(tables, TABLES)
            and bool(self.planner.in_room(start)[0])
            and not bool(self.planner.touches_table(start[:, None], tables[None])[0, 0])
        )

    def execute(
        self,
        world: KitchenWorld,
        params: Mapping[str, float],
        rng: np.random.Generator,
        record_trajectory: bool = False,
    ) -> Outcome:
        check_params(self, params)
        tables = self.tables(params)
        self._check_world(world, tables)
        self.check_context(params)
        paths = self.planner.plan(
            np.array([[params["x"], params["y"]]]), np.array([[params["x_g"], params["y_g"], params["phi_g"]]]), tables[None]
        )
        if not paths.found[0]:
            return Outcome(0.0, False, FAILURE_UNREACHABLE, final_state=self.start_state(world))
        self.follower.follow(paths.path(0))
        return run_pose_episode(
            world, self.follower, (params["x_g"], params["y_g"], params["phi_g"], 0.0), rng, self.timeout_s,
            record_trajectory, failure_check=lambda _world, touched: FAILURE_COLLISION if touched else None,
            watch_ball=True,
        )

    def _check_world(self, world: KitchenWorld, tables: np.ndarray) -> None:
        """The planner's tables must be the world's: same size, where the parameters say."""
        if not np.allclose(world.table_size_m, self.planner.table_size_m, atol=1e-6):
            raise ValueError(
                f"navigate plans around {self.planner.table_size_m} m tables, the world's are {world.table_size_m} m"
            )
        for table, expected in zip(TABLES, tables):
            actual = world.table_position(table)
            if np.hypot(*(np.asarray(actual) - expected)) > 1e-3:
                raise ValueError(
                    f"navigate: {table} stands at ({actual[0]:.3f}, {actual[1]:.3f}) but the parameters "
                    f"{table}_x, {table}_y say ({expected[0]:.3f}, {expected[1]:.3f})"
                )
