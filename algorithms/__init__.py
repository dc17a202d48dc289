"""Pure numerical AOCS ground processing (numpy/scipy/cvxpy), one module per physical subject, the
ports of every algorithm declared on it (ports.py) and the input checks they share (inputs.py).
Never imports the rest of fcp."""
