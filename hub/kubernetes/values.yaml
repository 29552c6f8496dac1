# Zero to JupyterHub on Kubernetes: the course's class hub when one server is not enough.
#   helm upgrade --install robotlab jupyterhub/jupyterhub --namespace robotlab \
#     --create-namespace --values hub/kubernetes/values.yaml
# Written from the chart's documentation; merged with the chart's defaults it validates against
# the chart's values.schema.yaml (checked by hand, chart source of July 2026, whose hub runs
# JupyterHub 5.5). Never installed on a cluster here (no Kubernetes on the development machine).
# The same course settings as the one-server hub (hub/jupyterhub_config.py): the course's
# image, each student's chapters in ~/robotlab-course, the Assignments tab on a shared
# nbgrader exchange, idle servers culled after an hour.
hub:
  config:
    # Replace with the university's login (OAuthenticator, LDAP, LTI); the one-server hub uses
    # local accounts (PAM), which a cluster does not have.
    JupyterHub:
      authenticator_class: dummy
    Authenticator:
      admin_users: [instructor]
      allowed_users: [instructor]  # and every student of the roster
    Spawner:
      default_url: /lab/tree/00-start-here.ipynb
      notebook_dir: ~/robotlab-course
  extraConfig:
    robotlab-accounts: |
      # One uid per hub user, so that the exchange's file permissions separate the students
      # as local accounts do on one server (the chart's default runs every pod as uid 1000).
      # The instructor's group (2000) owns the inbound; the students are not in it.
      def uid(spawner):
          return 10000 + spawner.user.id
      def gid(spawner):
          return 2000 if spawner.user.name == "instructor" else 100
      c.KubeSpawner.uid = uid
      c.KubeSpawner.gid = gid
  concurrentSpawnLimit: 64

singleuser:
  image:
    name: registry.example.org/robotlab-singleuser  # built from hub/kubernetes/Dockerfile
    tag: "2026.12"
  # the image's command: copy the chapters into ~/robotlab-course, then jupyterhub-singleuser
  cmd: ["python", "-m", "robotlab_tools.hub.server", "singleuser"]
  defaultUrl: /lab/tree/00-start-here.ipynb
  # measured on the one-server hub: a student's server with one kernel of the course's
  # notebooks about 300 MiB (see README, "A class on JupyterHub")
  memory:
    guarantee: 512M
    limit: 1G
  cpu:
    guarantee: 0.1
    limit: 1
  storage:
    capacity: 2Gi
    homeMountPath: /home/jovyan
    extraVolumes:
      1-nbgrader-exchange:
        name: nbgrader-exchange
        persistentVolumeClaim:
          claimName: robotlab-exchange  # ReadWriteMany (NFS, CephFS, a cloud file share)
    extraVolumeMounts:
      1-nbgrader-exchange:
        name: nbgrader-exchange
        mountPath: /srv/robotlab/exchange
  extraEnv:
    JUPYTER_CONFIG_PATH: /srv/robotlab/student-config:/opt/robotlab/jupyter-config
    JUPYTER_PLATFORM_DIRS: "1"

cull:
  enabled: true
  timeout: 3600
  every: 600

# Warm the nodes before a class: every node pulls the image before the first student logs in.
prePuller:
  continuous:
    enabled: true
scheduling:
  userScheduler:
    enabled: true
  podPriority:
    enabled: true
  userPlaceholder:
    enabled: true
    replicas: 4
