"""MCAP bags of co-simulation runs: schemas, writing, reading (rosbag2 layout).

- :mod:`.schema`: ``ros2msg`` definitions and RIHS01 hashes of installed types.
- :mod:`.writer`: :class:`BagWriter`, the crash-tolerant writer (recorder, in-process runs).
- :mod:`.reader`: :class:`Bag`, a reader that tolerates a file whose writer was killed;
  :mod:`.summary`: what it holds (:class:`BagSummary`); :mod:`.service_events`: the
  recorded service calls.
- :mod:`.flatten`: decoded messages as named columns with units (export, plot, verify).
- :mod:`.rosbags_support`: :func:`rosbags_typestore`, for reading a bag with ``rosbags``.
"""
from .reader import Bag, BagMessage, ReadStatus
from .service_events import service_exchanges
from .summary import BagSummary
from .rosbags_support import rosbags_typestore
from .writer import BagWriter

__all__ = ["Bag", "BagMessage", "BagSummary", "BagWriter", "ReadStatus", "rosbags_typestore",
           "service_exchanges"]
