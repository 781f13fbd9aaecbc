"""Getting an OpenGL context: offscreen through EGL (tests, `render`, `demo`, `bench`)."""

from __future__ import annotations

from typing import Any

import moderngl
import numpy as np
from pyglm import glm

from game.paths import SHADERS_DIR

GL_VERSION = 330


class RenderError(RuntimeError):
    """Nothing to draw with (no EGL or GL), or an unusable model or shader: one line."""


def create_offscreen_context() -> moderngl.Context:
    """A standalone context on EGL (Mesa llvmpipe where there is no GPU)."""
    settings: dict[str, Any] = {"backend": "egl"}
    try:
        return moderngl.create_context(standalone=True, require=GL_VERSION, **settings)
    except Exception as exc:  # moderngl raises plain Exceptions for a missing EGL/driver
        reason = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
        raise RenderError(
            f"no offscreen OpenGL {GL_VERSION // 100}.{GL_VERSION % 100 // 10} context through "
            f"EGL ({reason}); install Mesa's EGL (Debian: libegl1 libegl-mesa0 libgl1-mesa-dri)"
        ) from None


def load_program(ctx: moderngl.Context, name: str) -> moderngl.Program:
    """`shaders/NAME.glsl`, one file with `#if defined VERTEX_SHADER` / `FRAGMENT_SHADER`."""
    path = SHADERS_DIR / f"{name}.glsl"
    try:
        source = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise RenderError(f"{path}: cannot read shader: {exc.strerror}") from None
    header = f"#version {GL_VERSION}\n"
    try:
        return ctx.program(
            vertex_shader=header + "#define VERTEX_SHADER\n" + source,
            fragment_shader=header + "#define FRAGMENT_SHADER\n" + source,
        )
    except moderngl.Error as exc:
        first = str(exc).strip().splitlines()
        raise RenderError(f"{path}: shader does not compile: {' '.join(first[:3])}") from None


class Uniforms:
    """Typed access to a program's uniforms: `u["u_model"] = matrix`.

    glm matrices and vectors and numpy arrays are written as raw bytes; numbers and tuples
    are set as values. A name the program does not have is an error, not a silent no-op.
    """

    def __init__(self, program: moderngl.Program, source: str) -> None:
        self._program = program
        self._source = source

    def __setitem__(self, name: str, value: object) -> None:
        try:
            member = self._program[name]
        except KeyError:
            raise RenderError(
                f"{self._source}: no uniform {name!r} (unused in the shader?)"
            ) from None
        if not isinstance(member, moderngl.Uniform):
            raise RenderError(f"{self._source}: {name!r} is not a uniform")
        if isinstance(value, np.ndarray):
            member.write(value.astype("f4").tobytes())
        elif isinstance(value, glm.mat4 | glm.vec4 | glm.vec3 | glm.vec2):
            member.write(value.to_bytes())
        elif isinstance(value, bytes):
            member.write(value)
        else:
            member.value = value
