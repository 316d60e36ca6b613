"""A local-pool worker ends when its driver is killed without cleanup (SIGKILL): no
orphaned processes waiting for ever on their call queue."""
import os
import signal
import subprocess
import sys
import textwrap
import time

import pytest

DRIVER = textwrap.dedent('''
    import os, sys, time
    from loadsfw.plugins.executors.local import LocalExecutor

    def task(shared, item):
        if item == 0:
            print(os.getpid(), flush=True)     # a worker's pid, then block
        time.sleep(120)
        return item

    if __name__ == "__main__":
        ex = LocalExecutor(LocalExecutor.Options(workers=2))
        for _ in ex.map(task, [0, 1]):
            pass
''')


@pytest.mark.skipif(sys.platform == "win32", reason="POSIX signals")
def test_pool_workers_exit_when_the_driver_is_killed(tmp_path):
    script = tmp_path / "driver.py"
    script.write_text(DRIVER)
    drv = subprocess.Popen([sys.executable, str(script)], stdout=subprocess.PIPE, text=True)
    try:
        worker = int(drv.stdout.readline())
        os.kill(worker, 0)                         # the worker is alive
        drv.send_signal(signal.SIGKILL)
        drv.wait(10)
        deadline = time.monotonic() + 20
        while time.monotonic() < deadline:
            try:
                os.kill(worker, 0)
            except ProcessLookupError:
                break
            time.sleep(0.2)
        else:
            os.kill(worker, signal.SIGKILL)
            pytest.fail(f"worker {worker} still running 20 s after its driver was killed")
    finally:
        if drv.poll() is None:
            drv.kill()
