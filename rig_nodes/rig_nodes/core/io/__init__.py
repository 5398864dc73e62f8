"""File I/O cores of rigtwin: channel CSV, ISO-MME (ISO/TS 13499), TDMS and MDF4 (DAQ files),
sign conventions (SAE J211 <-> catalogue), NBDL data, atomic output."""
from rig_nodes.core.io.atomic import (
                     OutputError,
                     OutputExistsError,
                     atomic_directory,
                     atomic_write_bytes,
                     atomic_write_text,
                     ensure_new_output,
)
from rig_nodes.core.io.conventions import (
                     ChannelConversion,
                     ConventionError,
                     code_sign,
                     conversion,
                     conversions,
)
from rig_nodes.core.io.csv_io import (
                     CsvFormatError,
                     format_channel_csv,
                     read_channel_csv,
                     snap_sample_rate,
                     write_channel_csv,
)
from rig_nodes.core.io.daq import DaqChannel, DaqFormatError, read_mdf, read_tdms, select_channels
from rig_nodes.core.io.isomme import (
                     ChannelOrigin,
                     IsoMmeChannel,
                     IsoMmeError,
                     IsoMmeTest,
                     default_catalogue_codes,
                     read_isomme,
                     read_isomme_channel,
                     si_unit,
                     to_channelset,
                     to_channelsets,
                     write_isomme,
)
from rig_nodes.core.io.nbdl import NbdlFormatError, load_nbdl, read_nbdl_csv

__all__ = [
    "ChannelConversion", "ConventionError", "DaqChannel", "DaqFormatError", "code_sign",
    "conversion", "conversions", "read_mdf", "read_tdms", "select_channels",
    "ChannelOrigin", "CsvFormatError", "IsoMmeChannel", "IsoMmeError", "IsoMmeTest",
    "NbdlFormatError", "OutputError", "OutputExistsError", "atomic_directory",
    "atomic_write_bytes", "atomic_write_text",
    "default_catalogue_codes", "ensure_new_output", "format_channel_csv", "load_nbdl",
    "read_channel_csv", "read_isomme", "read_isomme_channel", "read_nbdl_csv", "si_unit",
    "snap_sample_rate", "to_channelset", "to_channelsets", "write_channel_csv", "write_isomme",
]
