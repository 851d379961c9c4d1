from glob import glob

from setuptools import find_packages, setup

package_name = 'hexapod_bringup'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/config/experiments', glob('config/experiments/*.yaml')),
        ('share/' + package_name + '/config/campaigns', glob('config/campaigns/*.yaml')),
        ('share/' + package_name + '/launch', glob('launch/*.launch.py')),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='Hexapod reactive locomotion maintainers',
    maintainer_email='maintainers@hexapod-reactive.org',
    description='Experiment configs, process orchestration, recording, replay and reports.',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'msg_echo = hexapod_bringup.msg_echo:main',
            'recorder = hexapod_bringup.recorder_node:main',
            'composed = hexapod_bringup.composed:main',
            'hexapod = hexapod_bringup.cli:main',
        ],
    },
)
