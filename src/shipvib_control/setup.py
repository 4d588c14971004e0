from setuptools import find_packages, setup

package_name = 'shipvib_control'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='shipvib developers',
    maintainer_email='dev@shipvib.invalid',
    description='Signal conditioning and IK (node signal_conditioner); run-level tools: recorder, report, offline.',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'signal_conditioner = shipvib_control.signal_conditioner:main',
            'recorder = shipvib_control.bag.recorder:main',
            'shipvib-report = shipvib_control.bag.report:main',
            'shipvib-offline = shipvib_control.graph.offline:main',
            'shipvib-run = shipvib_control.graph.launcher:main',
            'shipvib-motion = shipvib_control.motion.cli:main',
            'shipvib-ship = shipvib_control.seakeeping.cli:main',
            'shipvib-play = shipvib_control.bag.player:main',
            'scene = shipvib_control.scene.scene_node:main',
            'live_view = shipvib_control.view.live_view:main',
        ],
    },
)
