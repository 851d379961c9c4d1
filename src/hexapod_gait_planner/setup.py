from glob import glob

from setuptools import find_packages, setup

package_name = 'hexapod_gait_planner'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/config', glob('config/*.yaml')),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='Hexapod reactive locomotion maintainers',
    maintainer_email='maintainers@hexapod-reactive.org',
    description='Gait planner: tripod, ripple and wave gaits, Bezier swing, linear stance.',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'gait_planner = hexapod_gait_planner.planner_node:main',
        ],
    },
)
