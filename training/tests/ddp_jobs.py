"""test_ddp.py's driver, launched by torchrun: runs `densegrasp-train` command lines one
after the other in the same processes, so that several DDP runs pay for one launch. argv[1]
names a JSON list of jobs {"argv": [...], "delay_s": {RANK: SECONDS}}; a delay holds that
process back before the job starts (a late process: its clock starts later)."""

from __future__ import annotations

import json
import os
import sys
import time
from pathlib import Path

import torch.distributed as dist

from densegrasp_train.cli import main

if __name__ == "__main__":
    rank = os.environ["RANK"]
    for job in json.loads(Path(sys.argv[1]).read_text()):
        time.sleep(job.get("delay_s", {}).get(rank, 0.0))
        code = main(job["argv"])
        if code:
            sys.exit(code)
    if dist.is_initialized():
        dist.destroy_process_group()
