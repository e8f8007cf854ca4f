"""chiaro: HDR image I/O, luminance statistics, tone mapping and ray-traced ambient
occlusion on numpy arrays, from the C++ library behind the `chiaro` command line.

    import chiaro
    hdr = chiaro.read_image("memorial.hdr")            # float32 (height, width, 3)
    png, report = chiaro.tonemap(hdr, "reinhard")      # uint8 codes, and what was done
    chiaro.write_image("memorial.png", png)            # the bytes `chiaro tonemap` writes
    ao, bent = chiaro.ao_bake(vertices, triangles, samples=256)

Every long call releases the GIL, so threads run them in parallel. Bad arguments raise
ValueError, unreadable files OSError, with the library's one-line messages.
`python3 -m chiaro.batch` runs batches on a Dask cluster (docs/distributed.md).
"""

from ._chiaro import (  # noqa: F401  (the module's API)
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
