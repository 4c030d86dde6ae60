"""The sine source and three Feedthrough FMUs of bench_process as one SSP,
run to 60 s in steps of 1 ms by another tool, writing the results as CSV:

    process_chain.py fmpy     CHAIN.ssp OUT.csv   # fmpy.ssp.simulate_ssp, then fmpy.util.write_csv
    process_chain.py libcosim CHAIN.ssp OUT_DIR   # libcosim's file observer (CSV per slave, every step)
"""
import sys

tool, ssp, out = sys.argv[1:4]
stop, step = 60.0, 1e-3
if tool == "fmpy":
    from fmpy.ssp.simulation import simulate_ssp
    from fmpy.util import write_csv

    write_csv(out, simulate_ssp(ssp, stop_time=stop, step_size=step))
elif tool == "libcosim":
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver

    log_output_level(CosimLogLevel.ERROR)
    ex = CosimExecution.from_ssp_file(ssp_path=ssp, step_size=int(step * 1e9))
    ex.add_observer(CosimObserver.create_to_dir(out))
    assert ex.simulate_until(int(stop * 1e9))
else:
    sys.exit(f"unknown tool {tool}")
