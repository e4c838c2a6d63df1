"""pytest options of the project."""


def pytest_addoption(parser):
    parser.addoption("--update-golden", action="store_true", default=False,
                     help="regenerate tests/golden/ from fresh runs instead of comparing against it "
                          "(say why in the commit that records the new golden logs)")
