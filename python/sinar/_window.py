"""The window of ``render_mode="human"``: the environment's RGB frames shown with pygame, as
Gymnasium's ``HumanRendering`` wrapper shows them (pygame is needed only for this mode)."""

from __future__ import annotations

from typing import Any

import numpy as np
from gymnasium.error import DependencyNotInstalled


def check_render_mode(render_mode: str | None) -> None:
    """Refuses a render mode the environments do not have, naming the ones they have."""
    if render_mode not in (None, "human", "rgb_array"):
        raise ValueError(f"render_mode must be None, 'human' or 'rgb_array', not {render_mode!r}")


class Window:
    """A pygame window opened at the first frame, ticking at ``fps`` frames per second."""

    def __init__(self, fps: int):
        self.fps = fps
        self._window: Any = None
        self._clock: Any = None

    def show(self, frame: np.ndarray) -> None:
        try:
            import pygame
        except ImportError as e:
            raise DependencyNotInstalled(
                'render_mode="human" needs pygame (pip install pygame), or use '
                'render_mode="rgb_array"'
            ) from e
        pixels = np.transpose(frame, axes=(1, 0, 2))
        if self._window is None:
            pygame.display.init()
            self._window = pygame.display.set_mode(pixels.shape[:2])
            self._clock = pygame.time.Clock()
        self._window.blit(pygame.surfarray.make_surface(pixels), (0, 0))
        pygame.event.pump()
        self._clock.tick(self.fps)
        pygame.display.flip()

    def close(self) -> None:
        if self._window is not None:
            import pygame

            pygame.display.quit()
            self._window = self._clock = None

    def __getstate__(self) -> dict[str, Any]:
        return {"fps": self.fps}  # a copy opens its own window

    def __setstate__(self, state: dict[str, Any]) -> None:
        self.__init__(state["fps"])
