# The students' single-user image for Zero to JupyterHub on Kubernetes, built from the course's
# own pinned environment (environment.txt + hub/requirements.txt), with the same settings as the
# one-server hub: the course's jupyter-config/ (TCP_NODELAY), the students' UI and the exchange
# (written by robotlab_tools.hub.server), the chapters copied into ~/robotlab-course at every start without
# touching a student's edits. It carries no solution: course/ is not copied.
#
#   docker build -f hub/kubernetes/Dockerfile -t REGISTRY/robotlab-singleuser:TAG .
#
# (from the repository's root). Not built here: the development machine has no Docker daemon.
FROM python:3.11-slim-bookworm

ENV NB_USER=jovyan NB_UID=1000 HOME=/home/jovyan \
    DEBIAN_FRONTEND=noninteractive PIP_NO_CACHE_DIR=1 \
    ROBOTLAB=/opt/robotlab
RUN adduser --disabled-password --gecos "robotlab student" --uid ${NB_UID} \
        --home ${HOME} ${NB_USER} \
 && apt-get update && apt-get install --yes --no-install-recommends tini ca-certificates \
 && rm -rf /var/lib/apt/lists/*

WORKDIR ${ROBOTLAB}
COPY environment.txt pyproject.toml README.md ./
COPY hub/requirements.txt hub/requirements.txt
COPY robotlab/ robotlab/
COPY robotlab_tools/ robotlab_tools/
RUN python -m venv .venv \
 && .venv/bin/pip install --upgrade pip \
 && .venv/bin/pip install -r environment.txt -r hub/requirements.txt
COPY notebooks/ notebooks/
COPY jupyter-config/ jupyter-config/
# The students' server settings, for the exchange mounted at /srv/robotlab/exchange.
RUN .venv/bin/python -m robotlab_tools.hub.server server-configs --state /srv/robotlab

ENV PATH=${ROBOTLAB}/.venv/bin:${PATH} \
    JUPYTER_CONFIG_PATH=/srv/robotlab/student-config:${ROBOTLAB}/jupyter-config \
    JUPYTER_PLATFORM_DIRS=1
USER ${NB_UID}
WORKDIR ${HOME}
EXPOSE 8888
ENTRYPOINT ["tini", "--"]
# `singleuser` copies the chapters into ~/robotlab-course, then runs jupyterhub-singleuser there.
CMD ["python", "-m", "robotlab_tools.hub.server", "singleuser"]
