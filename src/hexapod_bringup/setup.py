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
        ('share/' + package_name + '/launch', glob('launch/*.launch.py')),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='Hexapod reactive locomotion maintainers',
    maintainer_email='maintainers@hexapod-reactive.org',
    description=('Running the graph: the node graph of an experiment, the orchestrator (one run as'
                 ' an object: claim, start, wait ready, supervise, stop, close), composition, '
                 'replay and redrive, the launch file.'),
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'composed = hexapod_bringup.composed:main',
        ],
    },
)
