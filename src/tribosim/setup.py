from glob import glob

from setuptools import find_packages, setup

package_name = 'tribosim'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test', 'tests']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/launch', glob('launch/*.launch.py')),
        ('share/' + package_name + '/config', ['tribosim/data/paper.yaml']),
    ],
    package_data={package_name: ['data/*.yaml', 'data/*.xml']},
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='tribosim developers',
    maintainer_email='tribosim@example.org',
    description='Orchestration of the tribodynamic co-simulation: configuration, in-process co-simulation, sweeps, MCAP recorder and bag tools, the tribosim command.',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'tribosim = tribosim.cli:console_main',
            'recorder = tribosim.ros.recorder_node:console_main',
        ],
    },
)
