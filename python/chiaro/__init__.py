"""chiaro: HDR image I/O, luminance statistics, tone mapping and ray-traced ambient
occlusion on numpy arrays, from the C++ library behind the `chiaro` command line.

    import chiaro
    hdr = chiaro.read_image("memorial.hdr")            # float32 (height, width, 3)
    png, report = chiaro.tonemap(hdr, "reinhard")      # uint8 codes, and what was done
    chiaro.write_image("memorial.png", png)            # the bytes `chiaro tonemap` writes
    ao, bent = chiaro.ao_bake(vertices, triangles, samples=256)
    frames = chiaro.render("builtin", frames=25, width=1280, height=720)

Every long call releases the GIL, so threads run them in parallel. Bad arguments raise
ValueError, unreadable files OSError, with the library's one-line messages.
`python3 -m chiaro.batch` runs batches on a Dask cluster (docs/distributed.md).
"""

from ._chiaro import (  # noqa: F401  (the module's API)
    Renderer,
    __version__,
    ao_bake,
    ao_bake_file,
    luminance_stats,
    operators,
    read_image,
    read_image_info,
    tonemap,
    tonemap_option_flags,
    tonemap_option_names,
    write_image,
)

__all__ = [
    "Renderer",
    "render",
    "ao_bake",
    "ao_bake_file",
    "luminance_stats",
    "operators",
    "read_image",
    "read_image_info",
    "tonemap",
    "tonemap_option_flags",
    "tonemap_option_names",
    "write_image",
]


def render(scene="builtin", *, frames=1, fps=25.0, **options):
    """render(scene='builtin', *, frames=1, fps=25, width=640, height=360, op='reinhard',
    ev100=None, adaptation=True, bloom=True, dither='ordered') -> list of uint8 arrays

    `chiaro render SCENE --frames N`: `frames` frames along the scene's camera path (t from
    0 to 1), `fps` apart for the eye's adaptation, on the GPU through headless EGL. For more
    control (the HDR frame, the adaptation state, a camera of your own timing) use
    chiaro.Renderer.
    """
    if frames < 1:
        raise ValueError(f"frames must be at least 1 (got {frames})")
    if not fps > 0:
        raise ValueError(f"fps must be > 0 (got {fps})")
    r = Renderer(scene, **options)
    return [r.render(0.0 if frames == 1 else f / (frames - 1), dt=1.0 / fps, cut=f == 0)
            for f in range(frames)]
