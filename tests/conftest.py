import pytest


@pytest.fixture(scope="session")
def catalog():
    from touchdown.catalogue import load_catalog

    return load_catalog()


@pytest.fixture(scope="session")
def model():
    from touchdown.physics import load_model

    return load_model()
