from setuptools import find_packages, setup

package_name = 'hexapod_viewing'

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
    maintainer='Hexapod reactive locomotion maintainers',
    maintainer_email='maintainers@hexapod-reactive.org',
    description=('Seeing a run: video and frames rendered from bags (MuJoCo offscreen), the '
                 'Foxglove WebSocket view of a bag or a live run.'),
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'foxglove_view = hexapod_viewing.foxglove_view:main',
        ],
    },
)
