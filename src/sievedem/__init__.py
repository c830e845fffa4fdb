"""sievedem: the DEM sieving study of a zero-gravity MSc thesis as a Snakemake pipeline."""

__version__ = "0.1.0"
